"""A bug in one request is logged and answered as an error; notifications are dropped."""

from __future__ import annotations

import pytest

pytest.importorskip("pygls")

from pygls.exceptions import JsonRpcInternalError, JsonRpcInvalidParams  # noqa: E402

from abpl.lsp.server import guarded  # noqa: E402


class FakeServer:
    def __init__(self) -> None:
        self.logged: list[str] = []

    def window_log_message(self, params) -> None:
        self.logged.append(params.message)


def test_request_bug_becomes_an_internal_error() -> None:
    @guarded
    def on_hover(ls, params):
        raise RuntimeError("simulated")

    ls = FakeServer()
    with pytest.raises(JsonRpcInternalError, match="internal error in on_hover: RuntimeError"):
        on_hover(ls, None)
    assert ls.logged and "simulated" in ls.logged[0]


def test_notification_bug_is_logged_and_dropped() -> None:
    @guarded
    def did_change(ls, params):
        raise KeyError("x")

    ls = FakeServer()
    assert did_change(ls, None) is None
    assert "KeyError" in ls.logged[0]


def test_protocol_errors_pass_through() -> None:
    @guarded
    def on_rename(ls, params):
        raise JsonRpcInvalidParams("`type` is a reserved word")

    with pytest.raises(JsonRpcInvalidParams):
        on_rename(FakeServer(), None)
