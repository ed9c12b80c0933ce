"""Client-server: starts pvserver on a free localhost port, runs the pvpython client
(client_render.py) against it, and stops the server.
Usage: python3 test_client_server.py OUTDIR"""
import os
import socket
import subprocess
import sys
import threading

out = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))


def run():
    """One server and one client; returns the client's exit code."""
    with socket.socket() as s:
        s.bind(('localhost', 0))
        port = s.getsockname()[1]
    server = subprocess.Popen(['pvserver', '--server-port=%d' % port, '--timeout=5'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    listening = threading.Event()

    def drain():
        # Read the server's output to its end, so that it never blocks on a full pipe.
        for line in server.stdout:
            print('pvserver: ' + line.rstrip(), flush=True)
            if 'Accepting connection' in line:
                listening.set()
        listening.set()

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    try:
        if not listening.wait(60) or server.poll() is not None:
            print('pvserver did not start listening', flush=True)
            return 1
        client = subprocess.run(['pvpython', os.path.join(here, 'client_render.py'), str(port), out],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                timeout=300)
        print(client.stdout, flush=True)
        return client.returncode
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
        reader.join(timeout=5)


sys.exit(run())
