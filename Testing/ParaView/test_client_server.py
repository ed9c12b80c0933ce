"""Client-server: starts pvserver on a free localhost port, runs the pvpython client
(client_render.py) against it, and stops the server.
Usage: python3 test_client_server.py OUTDIR"""
import os
import socket
import subprocess
import sys
import time

out = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
with socket.socket() as s:
    s.bind(('localhost', 0))
    port = s.getsockname()[1]
server = subprocess.Popen(['pvserver', '--server-port=%d' % port, '--timeout=5'],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
try:
    # pvserver says when it listens.
    deadline = time.time() + 60
    for line in server.stdout:
        print('pvserver: ' + line.rstrip(), flush=True)
        if 'Accepting connection' in line:
            break
        if time.time() > deadline:
            sys.exit('pvserver did not start listening')
    client = subprocess.run(['pvpython', os.path.join(here, 'client_render.py'), str(port), out],
                            timeout=300)
    sys.exit(client.returncode)
finally:
    server.terminate()
    try:
        server.wait(timeout=20)
    except subprocess.TimeoutExpired:
        server.kill()
