#!/usr/bin/env python3
"""Serves a folder on 127.0.0.1 with the headers that make a page
cross-origin isolated (COOP same-origin, COEP require-corp), without which a
browser gives no SharedArrayBuffer and so no WebAssembly threads.
Usage: web_server.py FOLDER PORT [--no-isolation] (PORT 0: any free port,
printed; --no-isolation leaves the headers out, as a plain server does,
which the tests use to check the page's module without threads)."""
import functools
import http.server
import sys


class IsolatedHandler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    isolated = True

    def end_headers(self):
        if self.isolated:
            self.send_header("Cross-Origin-Opener-Policy", "same-origin")
            self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
        self.send_header("Cache-Control", "no-cache")
        super().end_headers()

    def log_message(self, *args):
        pass  # the tests' output stays readable


def main():
    folder, port = sys.argv[1], int(sys.argv[2])
    IsolatedHandler.isolated = "--no-isolation" not in sys.argv[3:]
    handler = functools.partial(IsolatedHandler, directory=folder)
    with http.server.ThreadingHTTPServer(("127.0.0.1", port), handler) as server:
        print(f"serving {folder} on http://127.0.0.1:{server.server_address[1]}/", flush=True)
        server.serve_forever()


if __name__ == "__main__":
    main()
