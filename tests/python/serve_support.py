"""A `loom serve` started on a free port for the serve tests, and HTTP in a few lines."""

import re
import signal
import subprocess
import threading
import urllib.error
import urllib.request

from conftest import LOOM_EXE


class Served:
    """A running server: its process and address."""

    def __init__(self):
        self.proc = subprocess.Popen([LOOM_EXE, "serve", "--port", "0", "-q"],
                                     stderr=subprocess.PIPE, text=True)
        line = self.proc.stderr.readline()
        match = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert match, f"no address in {line!r}"
        self.url = f"http://127.0.0.1:{match.group(1)}"
        # Its log read as it comes: a full pipe would block the server.
        self.log = []
        self.reader = threading.Thread(target=lambda: self.log.extend(self.proc.stderr))
        self.reader.start()

    def request(self, path, data=None, timeout=60):
        """(status, content type, body) of GET path, or POST data (bytes)."""
        req = urllib.request.Request(self.url + path, data=data,
                                     method="GET" if data is None else "POST")
        try:
            with urllib.request.urlopen(req, timeout=timeout) as reply:
                return reply.status, reply.headers.get("Content-Type"), reply.read()
        except urllib.error.HTTPError as e:
            return e.code, e.headers.get("Content-Type"), e.read()

    def stop(self):
        """Ctrl-C: returns the exit code and what it printed since starting."""
        self.proc.send_signal(signal.SIGINT)
        code = self.proc.wait(timeout=60)
        self.reader.join(timeout=10)
        return code, "".join(self.log)
