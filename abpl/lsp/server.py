"""`abpl lsp`: the language server, on pygls. This module only wires protocol messages to
the feature modules; each handler is guarded so that a bug in one request is logged and
answered as an error while the server keeps serving."""

from __future__ import annotations

import functools
import logging
import traceback

from lsprotocol import types
from pygls.exceptions import JsonRpcException, JsonRpcInternalError, JsonRpcInvalidParams
from pygls.lsp.server import LanguageServer

from abpl import __version__
from abpl.fmt import format_program, format_recipe
from abpl.lsp import completion, hover, navigation, outline, tokens
from abpl.lsp.convert import Positions, to_filename, to_protocol, to_uri
from abpl.lsp.documents import Analysis, Documents

log = logging.getLogger("abpl.lsp")

_SYMBOL_KINDS = {
    "type": types.SymbolKind.Class,
    "property": types.SymbolKind.Property,
    "object": types.SymbolKind.Object,
    "group": types.SymbolKind.Array,
    "action": types.SymbolKind.Function,
    "goal": types.SymbolKind.Event,
    "relation": types.SymbolKind.Interface,
    "parameter": types.SymbolKind.Variable,
    "module": types.SymbolKind.Module,
}
_COMPLETION_KINDS = {
    "type": types.CompletionItemKind.Class,
    "property": types.CompletionItemKind.Property,
    "object": types.CompletionItemKind.Variable,
    "group": types.CompletionItemKind.Variable,
    "action": types.CompletionItemKind.Function,
    "goal": types.CompletionItemKind.Event,
    "relation": types.CompletionItemKind.Interface,
    "parameter": types.CompletionItemKind.Variable,
    "module": types.CompletionItemKind.Module,
    "keyword": types.CompletionItemKind.Keyword,
}


class ABPLServer(LanguageServer):
    """The server and its state (the open documents, what was published where)."""

    def __init__(self) -> None:
        super().__init__("abpl-lsp", __version__)
        self.docs = Documents()
        self.published: dict[str, set[str]] = {}  # document -> other files it published to

    def positions(self, analysis: Analysis) -> Positions:
        return Positions(analysis.sources, self.workspace.position_codec)

    def stdlib_prefix(self) -> str | None:
        from abpl.syntax.grammar_file import stdlib_dir

        try:
            return str(stdlib_dir())
        except FileNotFoundError:
            return None

    def publish(self, analysis: Analysis) -> None:
        positions = self.positions(analysis)
        by_file: dict[str, list[types.Diagnostic]] = {analysis.filename: []}
        for diag in analysis.diagnostics:
            file = diag.span.file if diag.span is not None else analysis.filename
            by_file.setdefault(file, []).append(to_protocol(diag, positions, analysis.filename))
        others = set(by_file) - {analysis.filename}
        for stale in self.published.get(analysis.filename, set()) - others:
            by_file.setdefault(stale, [])
        self.published[analysis.filename] = others
        for file, diags in by_file.items():
            self.text_document_publish_diagnostics(
                types.PublishDiagnosticsParams(uri=to_uri(file), diagnostics=diags)
            )

    def analysis(self, uri: str) -> Analysis:
        analysis = self.docs.get(to_filename(uri))
        if analysis is None:  # a request about a document never opened: read it as it is
            doc = self.workspace.get_text_document(uri)
            try:
                text = doc.source
            except OSError:  # nor is it on disk: an empty document
                text = ""
            analysis = self.docs.update(to_filename(uri), text)[0]
        return analysis


def guarded(fn):
    """Log an unexpected exception; answer a request with an error, drop a notification."""

    @functools.wraps(fn)
    def wrapper(ls: ABPLServer, params):
        try:
            return fn(ls, params)
        except JsonRpcException:
            raise
        except Exception as err:  # noqa: BLE001 - one request's bug must not stop the server
            message = f"abpl lsp: internal error in {fn.__name__}: {type(err).__name__}: {err}"
            log.error("%s\n%s", message, traceback.format_exc())
            ls.window_log_message(
                types.LogMessageParams(type=types.MessageType.Error, message=message)
            )
            if fn.__name__.startswith("did_"):
                return None
            raise JsonRpcInternalError(message) from err

    return wrapper


def build_server() -> ABPLServer:
    server = ABPLServer()

    def refresh(ls: ABPLServer, uri: str) -> None:
        doc = ls.workspace.get_text_document(uri)
        for analysis in ls.docs.update(to_filename(uri), doc.source):
            ls.publish(analysis)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @guarded
    def did_open(ls: ABPLServer, params: types.DidOpenTextDocumentParams) -> None:
        refresh(ls, params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @guarded
    def did_change(ls: ABPLServer, params: types.DidChangeTextDocumentParams) -> None:
        refresh(ls, params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @guarded
    def did_save(ls: ABPLServer, params: types.DidSaveTextDocumentParams) -> None:
        for analysis in ls.docs.saved(to_filename(params.text_document.uri)):
            ls.publish(analysis)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @guarded
    def did_close(ls: ABPLServer, params: types.DidCloseTextDocumentParams) -> None:
        name = to_filename(params.text_document.uri)
        ls.docs.close(name)
        for file in {name, *ls.published.pop(name, set())}:
            ls.text_document_publish_diagnostics(
                types.PublishDiagnosticsParams(uri=to_uri(file), diagnostics=[])
            )

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    @guarded
    def on_hover(ls: ABPLServer, params: types.HoverParams) -> types.Hover | None:
        a = ls.analysis(params.text_document.uri)
        positions = ls.positions(a)
        line, col = positions.from_protocol(a.filename, params.position)
        lines = positions.lines(a.filename)
        text = lines[line - 1] if 0 < line <= len(lines) else ""
        md = hover.hover_text(a.index, a.diagnostics, text, a.filename, line, col)
        if md is None:
            return None
        return types.Hover(contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=md))

    def symbol_at(ls: ABPLServer, uri: str, position: types.Position):
        a = ls.analysis(uri)
        if a.index is None:
            return a, None, None
        line, col = ls.positions(a).from_protocol(a.filename, position)
        hit = a.index.at(a.filename, line, col)
        return (a, *hit) if hit is not None else (a, None, None)

    def related_indexes(ls: ABPLServer, a: Analysis):
        """The analysis's index and those of the recipes checked against it."""
        out = [a.index] if a.index is not None else []
        root = a.blueprint or a.filename
        blue = ls.docs.get(root)
        if blue is not None and blue is not a and blue.index is not None:
            out.append(blue.index)
        for other in ls.docs.analyses.values():
            if other is not a and other.blueprint == root and other.index is not None:
                out.append(other.index)
        return out

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    @guarded
    def on_definition(ls: ABPLServer, params: types.DefinitionParams):
        a, sym, _ = symbol_at(ls, params.text_document.uri, params.position)
        if sym is None:
            return None
        return ls.positions(a).location(sym.name_span)

    @server.feature(types.TEXT_DOCUMENT_REFERENCES)
    @guarded
    def on_references(ls: ABPLServer, params: types.ReferenceParams):
        a, sym, _ = symbol_at(ls, params.text_document.uri, params.position)
        if sym is None:
            return []
        spans = navigation.references(
            sym, related_indexes(ls, a), params.context.include_declaration
        )
        return [_positions_for(ls, a, s.file).location(s) for s in spans]

    @server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
    @guarded
    def on_prepare_rename(ls: ABPLServer, params: types.PrepareRenameParams):
        a, sym, ref = symbol_at(ls, params.text_document.uri, params.position)
        if sym is None or sym.kind == "module":
            return None
        span = ref.span if ref is not None else sym.name_span
        return ls.positions(a).range(span)

    @server.feature(types.TEXT_DOCUMENT_RENAME)
    @guarded
    def on_rename(ls: ABPLServer, params: types.RenameParams):
        a, sym, _ = symbol_at(ls, params.text_document.uri, params.position)
        if sym is None:
            return None
        lib = ls.stdlib_prefix()
        try:
            spans = navigation.rename_spans(
                sym, related_indexes(ls, a), params.new_name, [lib] if lib else []
            )
        except navigation.RenameError as err:
            raise JsonRpcInvalidParams(str(err)) from err
        changes: dict[str, list[types.TextEdit]] = {}
        for s in spans:
            rng = _positions_for(ls, a, s.file).range(s)
            changes.setdefault(to_uri(s.file), []).append(
                types.TextEdit(range=rng, new_text=params.new_name)
            )
        return types.WorkspaceEdit(changes=changes)

    @server.feature(
        types.TEXT_DOCUMENT_COMPLETION,
        types.CompletionOptions(trigger_characters=[".", "("]),
    )
    @guarded
    def on_completion(ls: ABPLServer, params: types.CompletionParams):
        uri = params.text_document.uri
        doc = ls.workspace.get_text_document(uri)
        a = ls.analysis(uri)
        name = to_filename(uri)
        lines = doc.lines
        pos = doc.position_codec.position_from_client_units(lines, params.position)
        before = lines[pos.line][: pos.character] if pos.line < len(lines) else ""
        items = completion.complete(
            ls.docs.index_for(name), name, pos.line + 1, before.rstrip("\r\n"), a.kind == "recipe"
        )
        return types.CompletionList(
            is_incomplete=False,
            items=[
                types.CompletionItem(
                    label=i.label, kind=_COMPLETION_KINDS.get(i.kind), detail=i.detail or None
                )
                for i in items
            ],
        )

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @guarded
    def on_symbols(ls: ABPLServer, params: types.DocumentSymbolParams):
        a = ls.analysis(params.text_document.uri)
        index = a.index or ls.docs.index_for(a.filename)
        if index is None:
            return []
        positions = ls.positions(a)

        def convert(node: outline.Node) -> types.DocumentSymbol:
            s = node.symbol
            return types.DocumentSymbol(
                name=s.name,
                kind=_SYMBOL_KINDS[s.kind],
                range=positions.range(s.span),
                selection_range=positions.range(s.name_span),
                detail=s.detail,
                children=[convert(c) for c in node.children] or None,
            )

        return [convert(n) for n in outline.outline(index, a.filename)]

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    @guarded
    def on_formatting(ls: ABPLServer, params: types.DocumentFormattingParams):
        a = ls.analysis(params.text_document.uri)
        if a.program is None:
            return None  # it does not parse: the diagnostics say why
        out = (
            format_recipe(a.program, a.text)
            if a.kind == "recipe"
            else format_program(a.program, a.text)
        )
        if out == a.text:
            return []
        lines = a.text.split("\n")
        end = types.Position(line=len(lines), character=0)
        return [
            types.TextEdit(
                range=types.Range(start=types.Position(line=0, character=0), end=end),
                new_text=out,
            )
        ]

    @server.feature(
        types.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL,
        types.SemanticTokensLegend(
            token_types=list(tokens.TOKEN_TYPES), token_modifiers=list(tokens.TOKEN_MODIFIERS)
        ),
    )
    @guarded
    def on_tokens(ls: ABPLServer, params: types.SemanticTokensParams):
        a = ls.analysis(params.text_document.uri)
        positions = ls.positions(a)
        data = tokens.semantic_tokens(
            a.index,
            a.program,
            a.filename,
            positions.lines(a.filename),
            ls.workspace.position_codec.client_num_units,
            ls.stdlib_prefix(),
        )
        return types.SemanticTokens(data=data)

    return server


def _positions_for(ls: ABPLServer, a: Analysis, file: str) -> Positions:
    if file in a.sources:
        return ls.positions(a)
    other = ls.docs.get(file)
    return ls.positions(other) if other is not None else ls.positions(a)


def serve() -> None:
    """Serve over stdin/stdout until the client says exit."""
    build_server().start_io()
