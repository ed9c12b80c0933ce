// The ParaView plugin's enumerations (xml/VFRay.xml) against the library's tables: each
// property's EnumerationDomain lists every row, in order, with the row's index as its
// value and the row's label as its text. The XML is read as text: a property's element,
// its domain, and the attributes of each Entry.
#include "vfray/backend.h"
#include "vfray/integration_mode.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace
{

struct XmlEntry
{
  std::string value, text;
};

std::string pluginXml()
{
  std::ifstream in(VFRAY_PLUGIN_XML);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The Entry elements of the EnumerationDomain of the property named `property`; fails
/// the test (and returns none) where the property or its domain is missing.
std::vector<XmlEntry> enumEntries(const std::string& xml, const std::string& property)
{
  const std::size_t begin = xml.find("name=\"" + property + "\"");
  const std::size_t end = xml.find("</IntVectorProperty>", begin);
  if (begin == std::string::npos || end == std::string::npos)
  {
    ADD_FAILURE() << "no IntVectorProperty " << property << " in " << VFRAY_PLUGIN_XML;
    return {};
  }
  const std::string element = xml.substr(begin, end - begin);
  const std::size_t domain = element.find("<EnumerationDomain");
  const std::size_t domainEnd = element.find("</EnumerationDomain>");
  if (domain == std::string::npos || domainEnd == std::string::npos)
  {
    ADD_FAILURE() << property << " has no EnumerationDomain";
    return {};
  }
  const std::string entries = element.substr(domain, domainEnd - domain);
  const std::regex entryTag(R"(<Entry\b([^>]*)/>)"), attribute(R"re((\w+)\s*=\s*"([^"]*)")re");
  std::vector<XmlEntry> out;
  for (std::sregex_iterator e(entries.begin(), entries.end(), entryTag), last; e != last; ++e)
  {
    const std::string attributes = (*e)[1];
    std::map<std::string, std::string> a;
    for (std::sregex_iterator m(attributes.begin(), attributes.end(), attribute); m != last; ++m)
      a[(*m)[1]] = (*m)[2];
    out.push_back({ a["value"], a["text"] });
  }
  return out;
}

template <class E, std::size_t N>
void expectEntriesAreTheRows(const std::string& property, const vfray::EnumTable<E, N>& table)
{
  SCOPED_TRACE(property);
  const std::vector<XmlEntry> entries = enumEntries(pluginXml(), property);
  ASSERT_EQ(entries.size(), N) << "one Entry per row of the table";
  for (std::size_t i = 0; i < N; ++i)
  {
    EXPECT_EQ(entries[i].value, std::to_string(static_cast<int>(table[i].value))) << "entry " << i;
    EXPECT_EQ(entries[i].text, table[i].label) << "entry " << i;
  }
}

} // namespace

TEST(PluginXml, Readable)
{
  EXPECT_NE(pluginXml().find("VFRayVolumeRepresentation"), std::string::npos) << VFRAY_PLUGIN_XML;
}

TEST(PluginXml, BackendEntriesAreTheBackendsTable)
{
  expectEntriesAreTheRows("VFRayBackend", vfray::kBackends);
}

TEST(PluginXml, IntegrationEntriesAreTheModesTable)
{
  expectEntriesAreTheRows("VFRayIntegration", vfray::kIntegrationModes);
}
