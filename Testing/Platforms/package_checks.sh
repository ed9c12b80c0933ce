#!/usr/bin/env bash
# Run by test_package.sh inside the root, in /tmp/vfray-check (the package, the test
# scripts and baselines beside it): installs the package, checks it as test_package.sh
# says, removes it and checks what is left. Exit status 1 where a check failed.
#   usage: bash package_checks.sh RELEASE
set -eu
cd /tmp/vfray-check
export DEBIAN_FRONTEND=noninteractive
deb=$(ls vfray_*.deb)
echo "test_package: $deb in a clean $1 root, $(date -u '+%F %T') UTC"
apt-get update -qq > apt.log 2>&1 || { tail -20 apt.log; exit 1; }
start=$(date +%s)
apt-get install -y -qq "./$deb" >> apt.log 2>&1 || { tail -30 apt.log; exit 1; }
echo "installed with its dependencies in $(($(date +%s) - start)) s:" \
  "$(dpkg-query -W -f='${Package} ${Version}, ${Installed-Size} KiB installed' vfray)," \
  "ParaView $(dpkg-query -W -f='${Version}' paraview)"
echo "depends: $(dpkg-query -W -f='${Depends}' vfray)"
dpkg -L vfray | while read -r f; do [ -d "$f" ] || echo "$f"; done > files.txt
echo "files: $(wc -l < files.txt)"
sed 's/^/  /' files.txt
conf=$(sed -n 's/^conf="\(.*\)"$/\1/p' /var/lib/dpkg/info/vfray.postinst)
echo "the plugin lists that ParaView reads at start ($conf):"
sed 's/^/  /' "$conf"
# The checks' own tools: an X server.
apt-get install -y -qq xvfb xauth >> apt.log 2>&1 || { tail -30 apt.log; exit 1; }

status=0
run() { # NAME COMMAND...: one check, the end of its output indented, its outcome
  local name=$1
  shift
  if "$@" > "out/$name.log" 2>&1; then
    echo "passed: $name"
    sed 's/^/    /' "out/$name.log" | tail -4
  else
    echo "FAILED: $name"
    status=1
    sed 's/^/    /' "out/$name.log" | head -40
  fi
}
run pvpython xvfb-run -a pvpython Testing/ParaView/check_autoload.py out
run gui env VFRAY_PARAVIEW_TESTS=/tmp/vfray-check/Testing/ParaView timeout 300 xvfb-run -a \
  paraview --dr --test-script=gui.xml --test-directory=out --exit
grep -q "Success =  true" out/gui.log || { echo "FAILED: gui: the image comparison did not pass"; status=1; }
run python3 xvfb-run -a /usr/bin/python3 Testing/Mapper/test_regression.py Wavelet Testing/Data/Baseline out
tools() {
  /usr/bin/python3 - << 'PY'
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
src = vtkRTAnalyticSource()
src.SetWholeExtent(-8, 8, -8, 8, -8, 8)
tets = vtkDataSetTriangleFilter()
tets.SetInputConnection(src.GetOutputPort())
tets.TetrahedraOnlyOn()
for name, mode in (('wavelet', 'Binary'), ('appended', 'Appended')):
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputConnection(tets.GetOutputPort())
    getattr(writer, 'SetDataModeTo' + mode)()
    writer.SetFileName('out/%s.vtu' % name)
    if not writer.Write():
        raise SystemExit(1)
PY
  command -v vfray-convert vfray-bench
  # VTK's XML reader and the release's expat: a fact of the platform, not a check.
  if vfray-convert out/appended.vtu -o out/appended.vfs > out/appended.log 2>&1; then a=reads; else a="does not read"; fi
  echo "VTK's reader with libexpat1 $(dpkg-query -W -f='${Version}' libexpat1) $a a .vtu of appended data" > out/facts.txt
  vfray-convert out/wavelet.vtu -o out/wavelet.vfs --size 128x128
  vfray-bench --snapshot out/wavelet.vfs --backend openmp --frames 3 --warmup 1 > out/bench.txt
  grep -E "^(mesh|ms/frame|error)" out/bench.txt
}
run tools tools
cat out/facts.txt 2> /dev/null || true

apt-get remove -y -qq vfray >> apt.log 2>&1 || { tail -30 apt.log; exit 1; }
left=$(while read -r f; do if [ -e "$f" ]; then echo "$f"; fi; done < files.txt)
[ -z "$left" ] || { echo "FAILED: remove left $left"; status=1; }
if [ -e "$conf" ] && grep -q vfray "$conf"; then echo "FAILED: remove: $conf still names vfray"; status=1; fi
if dpkg-divert --list | grep -q vfray; then echo "FAILED: remove: $(dpkg-divert --list | grep vfray)"; status=1; fi
offered() {
  xvfb-run -a pvpython -c '
from paraview import simple as s
d = s.Show(s.Tetrahedralize(Input=s.Wavelet()))
print("offered:", list(d.Representation.Available))
raise SystemExit(1 if "VF-Ray Volume" in d.Representation.Available else 0)'
}
run removed offered
exit $status
