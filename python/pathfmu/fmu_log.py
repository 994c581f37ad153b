"""The FMUs' log messages: one process-wide logger behind fmpy's native proxy, routed per instance.

fmpy's native logger proxy (which formats the FMU's printf-style messages) keeps **one**
process-wide Python logger (a static ``s_logger`` in ``fmpy/logging``). Registering a
short-lived callback there leaves a dangling pointer once it is garbage-collected, and the next
message from any FMU in the process crashes it. So all instances share one immortal router
(:class:`_LogRouter`) and are told apart by ``componentEnvironment``; a :class:`LogCapture`
receives the messages of its own instance only.
"""

from __future__ import annotations

import sys
import weakref
from ctypes import byref
from typing import Any

from fmpy import calloc, free
from fmpy.fmi2 import (
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

STATUS_LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")


class LogCapture:
    """Collects one instance's log messages (and optionally echoes them).

    Messages of status ``fmi2Error`` and worse are always kept and, unless ``echo_errors`` is
    false (a caller that reports them itself), printed to stderr; the others are echoed only
    with ``echo``. This object receives the messages of its own instance only (see the module
    docstring for why they all pass through one router).
    """

    def __init__(self, echo: bool = False, max_messages: int = 1000, echo_errors: bool = True) -> None:
        self.messages: list[tuple[str, str, str]] = []
        self.echo = echo
        self.echo_errors = echo_errors
        self.max_messages = max_messages
        self.dropped = 0
        self.callbacks = _router_callbacks(self)

    def receive(self, instance: str, status: int, category: str, text: str) -> None:
        """Store one message (called by the router)."""
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        if len(self.messages) < self.max_messages or status >= 3:
            self.messages.append((label, category, text))
        else:
            self.dropped += 1
        if self.echo or (status >= 3 and self.echo_errors):
            print(f"[{label}] {instance}: {text}", file=sys.stderr)

    def lines(self) -> list[str]:
        """Captured messages as ``[LABEL] category: text`` lines."""
        return [f"[{label}] {cat}: {text}" for label, cat, text in self.messages]

    def errors(self) -> list[str]:
        """The texts of the messages of status ``fmi2Error`` or ``fmi2Fatal``, in order."""
        return [text for label, _, text in self.messages if label in ("ERROR", "FATAL")]


class _LogRouter:
    """The single, never-freed logger behind fmpy's native proxy (see :class:`LogCapture`)."""

    def __init__(self) -> None:
        self.sinks: "weakref.WeakValueDictionary[int, LogCapture]" = weakref.WeakValueDictionary()
        self.next_key = 1
        self.c_logger = fmi2CallbackLoggerTYPE(self._log)
        template = fmi2CallbackFunctions()
        template.logger = self.c_logger
        template.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        template.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.proxied = False
        try:
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(byref(template))  # replaces template.logger by the native proxy
            self.proxied = True
        except Exception:  # noqa: BLE001 - without the proxy the raw format string arrives
            pass
        self.template = template

    def _log(self, env: Any, instance: bytes, status: int, category: bytes, message: bytes) -> None:
        name = instance.decode("utf-8", "replace") if instance else ""
        text = message.decode("utf-8", "replace") if message else ""
        cat = category.decode("utf-8", "replace") if category else ""
        sink = self.sinks.get(int(env)) if env else None
        if sink is not None:
            sink.receive(name, status, cat, text)
        else:  # an instance created with fmpy's default callbacks: print as fmpy does
            label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
            print(f"[{label}] {text}")

    def callbacks_for(self, sink: LogCapture) -> fmi2CallbackFunctions:
        key = self.next_key
        self.next_key += 1
        self.sinks[key] = sink
        cb = fmi2CallbackFunctions()
        cb.logger = self.template.logger
        cb.allocateMemory = self.template.allocateMemory
        cb.freeMemory = self.template.freeMemory
        cb.componentEnvironment = key
        return cb


_ROUTER: list[_LogRouter] = []  # process-wide on purpose: mirrors fmpy's native s_logger


def _router_callbacks(sink: LogCapture) -> fmi2CallbackFunctions:
    if not _ROUTER:
        _ROUTER.append(_LogRouter())
    return _ROUTER[0].callbacks_for(sink)

