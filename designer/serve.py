#!/usr/bin/env python3
"""serve.py - the kick designer's static server (make designer): serves one directory on
127.0.0.1 only (never another address), .wasm as application/wasm.

    designer/serve.py [--port N] DIR      (default port 8642; 0 picks a free one)
"""
import argparse
import functools
import http.server
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import bk_version  # noqa: E402


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript",
                      ".json": "application/json"}

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")  # an edit of the page shows on reload
        super().end_headers()


def main():
    ap = argparse.ArgumentParser(description="Serve the kick designer on 127.0.0.1.")
    ap.add_argument("--port", type=int, default=8642, help="TCP port (0: any free one)")
    ap.add_argument("dir", help="the built site, build/designer/site")
    bk_version.add_version_argument(ap)
    a = ap.parse_args()
    if not os.path.isfile(os.path.join(a.dir, "index.html")):
        ap.error(f"{a.dir}: no index.html (make designer-site builds the site)")
    if not 0 <= a.port <= 65535:
        ap.error("--port must be within 0..65535")
    handler = functools.partial(Handler, directory=a.dir)
    try:
        srv = http.server.ThreadingHTTPServer(("127.0.0.1", a.port), handler)
    except OSError as e:
        print(f"serve.py: cannot listen on 127.0.0.1:{a.port}: {e.strerror}", file=sys.stderr)
        return 1
    print(f"kick designer: http://127.0.0.1:{srv.server_address[1]}/ (Ctrl-C stops)", flush=True)
    try:
        srv.serve_forever()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
