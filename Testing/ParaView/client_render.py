"""pvpython client of test_client_server.py: connects to the pvserver on localhost at
PORT, loads the plugin on both sides, renders the Wavelet as "VF-Ray Volume" on the
server (remote rendering forced) and writes OUTDIR/clientServerWavelet.png.
Usage: pvpython client_render.py PORT OUTDIR"""
import os
import sys

from paraview import simple as pvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv  # noqa: E402

port, out = int(sys.argv[1]), sys.argv[2]
pvs.Connect('localhost', port)
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=True, ns=globals())
pvs.LoadPlugin(vfray_pv.plugin_path(), remote=False, ns=globals())
# Every frame is rendered on the server and shipped to the client as an image.
pvs.GetSettingsProxy('RenderViewSettings').RemoteRenderThreshold = 0.0

source, array, tf, size = vfray_pv.wavelet()
view = vfray_pv.new_view(size)
display = vfray_pv.show_vfray(source, view, array, tf)
png = os.path.join(out, 'clientServerWavelet.png')
pvs.SaveScreenshot(png, view, ImageResolution=[size, size])
# Information properties come from the client's representation, which must not have
# rendered: the image is the server's.
display.UpdatePropertyInformation()
client_backend = display.GetProperty('VFRayActiveBackend').GetData()
rmse, dmax = vfray_pv.difference(png, os.path.join(vfray_pv.BASELINES, 'TestVFRayMapperWavelet.png'))
print('client-server: the client rendered with backend %r (none: the server did); %s vs the '
      'baseline: RMSE %.3g, max %.3g' % (client_backend, png, rmse, dmax))
# The server renders with the same mapper as pvbatch; its image reaches the client as
# 8-bit colour and alpha that the client blends over the background again, which moves
# a few hundred partly transparent pixels by up to four 8-bit steps (measured: RMSE
# 2.8e-4 to 3.1e-4, max 4/255). The limits leave room for that and not for a wrong image.
failed = client_backend != 'none' or rmse > 1e-3 or dmax > 6.0 / 255.0
vfray_pv.close_views()
pvs.Disconnect()
sys.exit(1 if failed else 0)
