"""A pygls client that drives `abpl lsp` in a subprocess as an editor does (tests, bench).

Synchronous on the outside: it owns an event loop and runs it only while it waits, with a
deadline on every wait, so that a hung server fails the caller instead of hanging it.
"""

from __future__ import annotations

import asyncio
import sys
import time
from pathlib import Path

from lsprotocol import types
from pygls.lsp.client import BaseLanguageClient
from pygls.uris import from_fs_path


class ServerDied(RuntimeError):
    """The server process exited (or stopped answering) while the client needed it."""


class Editor:
    """One `abpl lsp` process and the documents opened in it."""

    def __init__(self, cmd: list[str] | None = None, deadline: float = 10.0) -> None:
        self.cmd = cmd or [sys.executable, "-m", "abpl", "lsp"]
        self.deadline = deadline
        self.loop = asyncio.new_event_loop()
        self.client = BaseLanguageClient("abpl-test-editor", "1")
        self.diagnostics: dict[str, list[types.Diagnostic]] = {}
        self.versions: dict[str, int] = {}
        self.logs: list[str] = []
        self._published = asyncio.Event()

        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def on_diagnostics(params: types.PublishDiagnosticsParams) -> None:
            self.diagnostics[params.uri] = list(params.diagnostics)
            self._published.set()

        @self.client.feature(types.WINDOW_LOG_MESSAGE)
        def on_log(params: types.LogMessageParams) -> None:
            self.logs.append(params.message)

    # ---- lifetime ----
    def start(self, root: Path | None = None) -> types.InitializeResult:
        self._run(self.client.start_io(*self.cmd))
        result = self._run(
            self.client.initialize_async(
                types.InitializeParams(
                    capabilities=types.ClientCapabilities(),
                    root_uri=from_fs_path(str(root)) if root else None,
                )
            )
        )
        self.client.initialized(types.InitializedParams())
        return result

    def stop(self) -> int | None:
        """Shut the server down politely, else kill it; returns its exit status."""
        server = self.client._server
        try:
            if server is not None and server.returncode is None:
                self._run(self.client.shutdown_async(None), timeout=5)
                self.client.exit(None)
                self._run(asyncio.wait_for(server.wait(), 5), timeout=6)
        except (TimeoutError, ServerDied, RuntimeError, ConnectionError):
            pass
        finally:
            if server is not None and server.returncode is None:
                server.kill()
                self.loop.run_until_complete(server.wait())
            try:
                self._run(self.client.stop(), timeout=5)
            except Exception:  # noqa: BLE001 - already stopping
                pass
            self.loop.close()
        return server.returncode if server is not None else None

    @property
    def alive(self) -> bool:
        server = self.client._server
        return server is not None and server.returncode is None

    def __enter__(self) -> Editor:
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    # ---- documents ----
    def open(self, path: Path | str, text: str | None = None) -> str:
        uri = (
            from_fs_path(str(path))
            if not str(path).startswith(("file:", "untitled:"))
            else str(path)
        )
        text = Path(path).read_text(encoding="utf-8") if text is None else text
        self.versions[uri] = 1
        self.diagnostics.pop(uri, None)  # wait for this text's, not an earlier one's
        self._published.clear()
        self.client.text_document_did_open(
            types.DidOpenTextDocumentParams(
                text_document=types.TextDocumentItem(
                    uri=uri, language_id="abpl", version=1, text=text
                )
            )
        )
        return uri

    def change(self, uri: str, text: str) -> None:
        """Replace the whole text (what most fuzzing needs)."""
        self._did_change(uri, types.TextDocumentContentChangeWholeDocument(text=text))

    def edit(
        self, uri: str, line: int, character: int, end_line: int, end_character: int, new: str
    ) -> None:
        """An incremental edit (0-based positions), as editors send when one types."""
        span = types.Range(
            start=types.Position(line=line, character=character),
            end=types.Position(line=end_line, character=end_character),
        )
        self._did_change(uri, types.TextDocumentContentChangePartial(range=span, text=new))

    def _did_change(self, uri: str, content) -> None:
        self.versions[uri] += 1
        self.diagnostics.pop(uri, None)
        self._published.clear()
        self.client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(
                    uri=uri, version=self.versions[uri]
                ),
                content_changes=[content],
            )
        )

    def close(self, uri: str) -> None:
        self.client.text_document_did_close(
            types.DidCloseTextDocumentParams(text_document=types.TextDocumentIdentifier(uri=uri))
        )

    def wait_diagnostics(self, uri: str, timeout: float | None = None) -> list[types.Diagnostic]:
        """Wait until diagnostics for `uri` are published after the last open/change."""
        end = time.monotonic() + (timeout or self.deadline)
        while True:
            left = end - time.monotonic()
            if left <= 0:
                raise ServerDied(f"no diagnostics for {uri} within the deadline")
            self._run(asyncio.wait_for(self._published.wait(), left), timeout=left + 1)
            if uri in self.diagnostics:
                self._published.clear()
                return self.diagnostics[uri]

    # ---- requests ----
    def _doc(self, uri: str) -> types.TextDocumentIdentifier:
        return types.TextDocumentIdentifier(uri=uri)

    def hover(self, uri: str, line: int, character: int) -> types.Hover | None:
        return self._run(
            self.client.text_document_hover_async(
                types.HoverParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                )
            )
        )

    def definition(self, uri: str, line: int, character: int):
        return self._run(
            self.client.text_document_definition_async(
                types.DefinitionParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                )
            )
        )

    def references(self, uri: str, line: int, character: int, declaration: bool = True):
        return self._run(
            self.client.text_document_references_async(
                types.ReferenceParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                    context=types.ReferenceContext(include_declaration=declaration),
                )
            )
        )

    def completion(self, uri: str, line: int, character: int) -> list[types.CompletionItem]:
        result = self._run(
            self.client.text_document_completion_async(
                types.CompletionParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                )
            )
        )
        if result is None:
            return []
        return list(result.items if isinstance(result, types.CompletionList) else result)

    def symbols(self, uri: str):
        return self._run(
            self.client.text_document_document_symbol_async(
                types.DocumentSymbolParams(text_document=self._doc(uri))
            )
        )

    def formatting(self, uri: str):
        return self._run(
            self.client.text_document_formatting_async(
                types.DocumentFormattingParams(
                    text_document=self._doc(uri),
                    options=types.FormattingOptions(tab_size=2, insert_spaces=True),
                )
            )
        )

    def prepare_rename(self, uri: str, line: int, character: int):
        return self._run(
            self.client.text_document_prepare_rename_async(
                types.PrepareRenameParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                )
            )
        )

    def rename(self, uri: str, line: int, character: int, new_name: str):
        return self._run(
            self.client.text_document_rename_async(
                types.RenameParams(
                    text_document=self._doc(uri),
                    position=types.Position(line=line, character=character),
                    new_name=new_name,
                )
            )
        )

    def semantic_tokens(self, uri: str) -> list[int]:
        result = self._run(
            self.client.text_document_semantic_tokens_full_async(
                types.SemanticTokensParams(text_document=self._doc(uri))
            )
        )
        return list(result.data) if result is not None else []

    def _run(self, coro, timeout: float | None = None):
        if not self.alive and self.client._server is not None:
            coro.close()
            raise ServerDied(f"the server exited with status {self.client._server.returncode}")
        try:
            return self.loop.run_until_complete(asyncio.wait_for(coro, timeout or self.deadline))
        except TimeoutError as err:
            raise ServerDied("the server did not answer within the deadline") from err
