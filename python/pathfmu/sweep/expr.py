"""A small, safe arithmetic expression language for the derived parameters of a sweep spec.

``[derived]`` entries such as ``plant.Iz = "1964 * plant.m / 1410"`` or ``controller.mu_est =
"road.mu"`` are parsed once by :func:`parse` into an :class:`Expression` (a tree of tuples) and
evaluated per run with the drawn values. Nothing is handed to Python's ``eval``: the grammar below
is all there is.

Grammar (usual precedence, ``**`` binds tighter than unary minus and is right-associative, as in
Python)::

    expr    := term (("+" | "-") term)*
    term    := unary (("*" | "/" | "%") unary)*
    unary   := ("+" | "-") unary | power
    power   := atom ("**" unary)?
    atom    := NUMBER | NAME | FUNC "(" expr ("," expr)* ")" | "(" expr ")"
    NUMBER  := decimal literal, optional fraction and exponent: 1, 0.5, .5, 1e-3, 2.5E+4
    NAME    := section "." key (e.g. plant.m, road.mu, var.scale) or a constant: pi, e

Functions: ``abs min max sqrt exp log log10 sin cos tan atan atan2 hypot floor ceil clip``
(``clip(x, lo, hi)``; ``min``/``max`` take one or more arguments). Every value is a float;
a result or intermediate that is not finite (division by zero, ``sqrt(-1)``, overflow) is an
:class:`ExpressionError` naming the expression. Expressions are limited to
:data:`MAX_LENGTH` characters and :data:`MAX_DEPTH` levels of nesting.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Callable, Mapping

MAX_LENGTH = 1000
"""Longest accepted expression text [characters]."""
MAX_DEPTH = 64
"""Deepest accepted nesting of parentheses, function calls and unary operators."""

CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e}
"""Names that stand for numbers."""


def _clip(x: float, lo: float, hi: float) -> float:
    if lo > hi:
        raise ValueError(f"clip bounds {lo} > {hi}")
    return min(max(x, lo), hi)


FUNCTIONS: dict[str, tuple[Callable[..., float], int, int | None]] = {
    "abs": (abs, 1, 1),
    "min": (min, 1, None),
    "max": (max, 1, None),
    "sqrt": (math.sqrt, 1, 1),
    "exp": (math.exp, 1, 1),
    "log": (math.log, 1, 1),
    "log10": (math.log10, 1, 1),
    "sin": (math.sin, 1, 1),
    "cos": (math.cos, 1, 1),
    "tan": (math.tan, 1, 1),
    "atan": (math.atan, 1, 1),
    "atan2": (math.atan2, 2, 2),
    "hypot": (math.hypot, 2, 2),
    "floor": (lambda x: float(math.floor(x)), 1, 1),
    "ceil": (lambda x: float(math.ceil(x)), 1, 1),
    "clip": (_clip, 3, 3),
}
"""Function name → (function, least, most arguments; None = any number)."""


class ExpressionError(ValueError):
    """An expression does not parse, names something undefined, or evaluates to a non-finite value."""


_TOKEN = re.compile(
    r"\s*(?:"
    r"(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)?)"
    r"|(?P<op>\*\*|[-+*/%(),])"
    r")"
)


@dataclass(frozen=True)
class Token:
    """One lexical token: kind ("number", "name", "op", "end"), its text and position."""

    kind: str
    text: str
    pos: int


def tokenize(text: str) -> list[Token]:
    """The tokens of ``text``, ending with an "end" token; raises on any other character."""
    tokens = []
    pos = 0
    while True:
        while pos < len(text) and text[pos].isspace():
            pos += 1
        if pos == len(text):
            tokens.append(Token("end", "", pos))
            return tokens
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            raise ExpressionError(f"unexpected character {text[pos]!r} at position {pos} in {text!r}")
        kind = m.lastgroup or "op"
        tokens.append(Token(kind, m.group(kind), m.start(kind)))
        pos = m.end()


# Tree nodes: ("num", value) | ("name", name) | ("neg", node) | ("bin", op, left, right)
#             | ("call", fname, (args...))
Node = tuple[Any, ...]


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens = tokenize(text)
        self.i = 0
        self.depth = 0

    def peek(self) -> Token:
        return self.tokens[self.i]

    def take(self) -> Token:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def fail(self, tok: Token, what: str) -> ExpressionError:
        seen = "the end" if tok.kind == "end" else repr(tok.text)
        return ExpressionError(f"{what} at position {tok.pos} in {self.text!r}, found {seen}")

    def expect(self, text: str) -> None:
        tok = self.take()
        if tok.kind != "op" or tok.text != text:
            raise self.fail(tok, f"expected {text!r}")

    def nest(self) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExpressionError(f"expression nested deeper than {MAX_DEPTH} levels: {self.text!r}")

    def expr(self) -> Node:
        node = self.term()
        while self.peek().kind == "op" and self.peek().text in "+-":
            op = self.take().text
            node = ("bin", op, node, self.term())
        return node

    def term(self) -> Node:
        node = self.unary()
        while self.peek().kind == "op" and self.peek().text in ("*", "/", "%"):
            op = self.take().text
            node = ("bin", op, node, self.unary())
        return node

    def unary(self) -> Node:
        tok = self.peek()
        if tok.kind == "op" and tok.text in "+-":
            self.take()
            self.nest()
            inner = self.unary()
            self.depth -= 1
            return ("neg", inner) if tok.text == "-" else inner
        return self.power()

    def power(self) -> Node:
        base = self.atom()
        if self.peek().kind == "op" and self.peek().text == "**":
            self.take()
            self.nest()
            exponent = self.unary()
            self.depth -= 1
            return ("bin", "**", base, exponent)
        return base

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == "number":
            return ("num", float(tok.text))
        if tok.kind == "name":
            if self.peek().kind == "op" and self.peek().text == "(":
                return self.call(tok)
            if "." in tok.text:
                return ("name", tok.text)
            if tok.text in CONSTANTS:
                return ("num", CONSTANTS[tok.text])
            raise ExpressionError(
                f"unknown name {tok.text!r} at position {tok.pos} in {self.text!r}: parameters are "
                f"written section.key (plant.m, road.mu, var.x); constants: {sorted(CONSTANTS)}")
        if tok.kind == "op" and tok.text == "(":
            self.nest()
            node = self.expr()
            self.expect(")")
            self.depth -= 1
            return node
        raise self.fail(tok, "expected a number, a name, a function call or '('")

    def call(self, name_tok: Token) -> Node:
        name = name_tok.text
        if name not in FUNCTIONS:
            raise ExpressionError(f"unknown function {name!r} at position {name_tok.pos} in {self.text!r}; "
                                  f"functions: {sorted(FUNCTIONS)}")
        self.expect("(")
        self.nest()
        args = [self.expr()]
        while self.peek().kind == "op" and self.peek().text == ",":
            self.take()
            args.append(self.expr())
        self.expect(")")
        self.depth -= 1
        _, least, most = FUNCTIONS[name]
        if len(args) < least or (most is not None and len(args) > most):
            count = str(least) if least == most else f"{least} or more"
            raise ExpressionError(f"{name}() takes {count} argument(s), got {len(args)} in {self.text!r}")
        return ("call", name, tuple(args))


def _names(node: Node, out: set[str]) -> None:
    kind = node[0]
    if kind == "name":
        out.add(node[1])
    elif kind == "neg":
        _names(node[1], out)
    elif kind == "bin":
        _names(node[2], out)
        _names(node[3], out)
    elif kind == "call":
        for arg in node[2]:
            _names(arg, out)


_BINARY: dict[str, Callable[[float, float], float]] = {
    "+": lambda a, b: a + b,
    "-": lambda a, b: a - b,
    "*": lambda a, b: a * b,
    "/": lambda a, b: a / b,
    "%": math.fmod,
    "**": lambda a, b: a ** b,
}


@dataclass(frozen=True)
class Expression:
    """A parsed expression: :attr:`names` it reads, :meth:`evaluate` over a mapping of values."""

    text: str
    tree: Node
    names: frozenset[str]

    def evaluate(self, values: Mapping[str, float]) -> float:
        """The value with ``values[name]`` for every name; raises :class:`ExpressionError` when a
        name is missing or not a number, or when any intermediate result is not finite."""
        return self._eval(self.tree, values)

    def _eval(self, node: Node, values: Mapping[str, float]) -> float:
        kind = node[0]
        if kind == "num":
            return node[1]
        if kind == "name":
            if node[1] not in values:
                raise ExpressionError(f"{node[1]} is not defined (in {self.text!r})")
            value = values[node[1]]
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ExpressionError(f"{node[1]} = {value!r} is not a number (in {self.text!r})")
            return self._finite(float(value), node[1])
        if kind == "neg":
            return -self._eval(node[1], values)
        try:
            if kind == "bin":
                result = _BINARY[node[1]](self._eval(node[2], values), self._eval(node[3], values))
            else:
                fn = FUNCTIONS[node[1]][0]
                result = float(fn(*(self._eval(a, values) for a in node[2])))
        except (ZeroDivisionError, OverflowError, ValueError) as exc:
            if isinstance(exc, ExpressionError):
                raise
            raise ExpressionError(f"{self.text!r} cannot be evaluated: {exc} (values {dict(values)})") from None
        if isinstance(result, complex):
            raise ExpressionError(f"{self.text!r} has a complex result (values {dict(values)})")
        return self._finite(result, node[1])

    def _finite(self, value: float, where: str) -> float:
        if not math.isfinite(value):
            raise ExpressionError(f"{self.text!r} is not finite ({where} gives {value})")
        return value


def parse(text: str) -> Expression:
    """Parse ``text`` (see the module docstring for the grammar)."""
    if not isinstance(text, str):
        raise ExpressionError(f"an expression is a string, got {text!r}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    parser = _Parser(text)
    tree = parser.expr()
    if parser.peek().kind != "end":
        raise parser.fail(parser.peek(), "expected an operator or the end")
    names: set[str] = set()
    _names(tree, names)
    return Expression(text=text, tree=tree, names=frozenset(names))
