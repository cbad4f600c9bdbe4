"""Fuzzy inference systems (fuzzylite FLL, MATLAB FIS, IEC 61131-7 FCL) evaluated on numpy
arrays, vectorised (and parallel) in Rust.

Three ways to a :class:`System`, as ``json.load`` / ``json.loads``:

- :func:`load` — a file (a path, or an open text file); the format from the extension.
- :func:`loads` — the text of a system; the format from ``format=`` or its first keyword.
- :func:`build` — in code: :class:`Input` and :class:`Output` variables with terms, and
  :class:`Rule` s written with ``&``, ``|``, ``~`` (as scikit-fuzzy's ``ctrl`` API) or as
  FLL rule text. The system is written as FLL and read by the same reader as a file.

>>> s = fractrack.fuzzy.load("fis/fuzzy-fopidf.fll")                # doctest: +SKIP
>>> s.evaluate(e_v=np.linspace(-1, 1, 5), e_omega=0.0)["k_p"].shape  # doctest: +SKIP
(5,)
>>> s.evaluate(e_v=0.0, e_omega=0.0)["k_p"]                          # doctest: +SKIP
10.0
"""

import math as _math
import os as _os
import re as _re
import typing as _t

import numpy as _np

from . import _fractrack

__all__ = [
    "Input",
    "Output",
    "Rule",
    "System",
    "Term",
    "bell",
    "build",
    "constant",
    "gaussian",
    "linear",
    "load",
    "loads",
    "sigmoid",
    "trapezoid",
    "triangle",
]

_Number = _t.Union[float, int]


class System:
    """A compiled fuzzy system (made by :func:`load`, :func:`loads` or :func:`build`).

    Attributes:
        name: the engine's name.
        inputs: ``(name, min, max)`` of each input variable, in order (units as the file says;
            the paper's scheduler: ``e_v`` m/s, ``e_omega`` rad/s).
        outputs: ``(name, min, max)`` of each output variable.
        fell_back: after :meth:`evaluate`, per output, how many points took the output's
            default (no rule fired).
    """

    def __init__(self, core: _t.Any) -> None:
        self._core = core
        self.fell_back: _t.Dict[str, int] = {}

    @property
    def name(self) -> str:
        return str(self._core.name)

    @property
    def inputs(self) -> _t.List[_t.Tuple[str, float, float]]:
        return list(self._core.inputs)

    @property
    def outputs(self) -> _t.List[_t.Tuple[str, float, float]]:
        return list(self._core.outputs)

    def evaluate(self, *args: _t.Any, **kwargs: _t.Any) -> _t.Dict[str, _t.Any]:
        """Evaluates the system at every point of the broadcast inputs.

        Inputs are given positionally in the system's order or by variable name
        (``evaluate(e_v=..., e_omega=...)``): numbers or arrays of any shape that broadcast
        together (numpy rules). Returns one value per output: a Python ``float`` when every
        input is a scalar (a number or a 0-d array), else a float64 array of the broadcast
        shape.

        Raises:
            ArgumentError: a missing, unknown or NaN input (naming the variable and the point).
        """
        names = [n for n, _, _ in self._core.inputs]
        if len(args) > len(names):
            raise _fractrack.ArgumentError(
                f"evaluate: {len(args)} positional inputs, the system has {len(names)} ({', '.join(names)})"
            )
        values: _t.Dict[str, _t.Any] = dict(zip(names, args))
        for k, v in kwargs.items():
            if k not in names:
                raise _fractrack.ArgumentError(
                    f"{k} = ...: not an input variable of {self.name} (its inputs: {', '.join(names)})"
                )
            if k in values:
                raise _fractrack.ArgumentError(f"{k}: given twice (positionally and by name)")
            values[k] = v
        missing = [n for n in names if n not in values]
        if missing:
            raise _fractrack.ArgumentError(f"evaluate: missing input(s) {', '.join(missing)}")
        arrays = _np.broadcast_arrays(*[_np.asarray(values[n], dtype=_np.float64) for n in names])
        shape = arrays[0].shape if arrays else ()
        flat = [_np.ascontiguousarray(a, dtype=_np.float64).ravel() for a in arrays]
        outs, fell = self._core.evaluate(flat)
        self.fell_back = {n: c for (n, _, _), c in zip(self._core.outputs, fell)}
        if shape == ():
            return {n: float(o[0]) for (n, _, _), o in zip(self._core.outputs, outs)}
        return {n: o.reshape(shape) for (n, _, _), o in zip(self._core.outputs, outs)}

    def to_fll(self) -> str:
        """The system as fuzzylite FLL text."""
        return str(self._core.to_text("fll"))

    def to_fis(self) -> str:
        """The system as MATLAB FIS text."""
        return str(self._core.to_text("fis"))

    def to_fcl(self) -> str:
        """The system as IEC 61131-7 FCL text."""
        return str(self._core.to_text("fcl"))

    def __repr__(self) -> str:
        ins = ", ".join(n for n, _, _ in self.inputs)
        outs = ", ".join(n for n, _, _ in self.outputs)
        return f"<fractrack.fuzzy.System {self.name!r}: ({ins}) -> ({outs})>"


_KEYWORDS = "`Engine:` (FLL), `[System]` (FIS) or `FUNCTION_BLOCK` (FCL)"


def load(
    file: _t.Union[str, "_os.PathLike[str]", _t.TextIO],
    centroid: _t.Optional[str] = None,
) -> System:
    """Reads a fuzzy system from a file.

    Args:
        file: a path (``str`` or ``os.PathLike``; the format from the extension: ``.fll``,
            ``.fis``, ``.fcl``), or an open text file (anything with ``read()``; the format
            from its ``name``'s extension, else from its first keyword as :func:`loads`).
            The text of a system is not a path: give it to :func:`loads`.
        centroid: how integral defuzzifiers integrate, as ``fractrack fis eval --centroid``:
            ``"exact"`` (closed form / adaptive: fractrack's default for the centroid),
            ``"fuzzylite"`` (midpoint rule at the file's resolution), ``"fuzzylite:R"``
            (R midpoints, as pyfuzzylite with resolution R), ``"matlab"`` (101 points including
            both ends), ``"matlab:N"``. ``None``: what the file says (its centroid exact).

    Raises:
        FuzzyError: the file cannot be read or the system is invalid (naming file and line).
        ArgumentError: an unknown ``centroid``, or a str that is the text of a system.
    """
    if hasattr(file, "read"):
        text = file.read()  # type: ignore[union-attr]
        name = str(getattr(file, "name", "<file>"))
        ext = _os.path.splitext(name)[1].lstrip(".").lower()
        fmt = ext if ext in ("fll", "fis", "fcl") else None
        return loads(text, format=fmt, centroid=centroid, name=name)
    if isinstance(file, str) and "\n" in file and not _os.path.exists(file):
        raise _fractrack.ArgumentError(
            f"file = {file[:40]!r}...: this is the text of a system, not a path: "
            "use fractrack.fuzzy.loads(text)"
        )
    if not isinstance(file, (str, _os.PathLike)):
        raise _fractrack.ArgumentError(
            f"file = {file!r}: expected a path or an open text file (text: fractrack.fuzzy.loads)"
        )
    return System(_fractrack.FuzzySystemCore(_os.fspath(file), centroid))


def loads(
    text: str,
    format: _t.Optional[str] = None,
    centroid: _t.Optional[str] = None,
    name: str = "<text>",
) -> System:
    """Reads a fuzzy system from its text.

    Args:
        text: the system in FLL, FIS or FCL.
        format: ``"fll"``, ``"fis"`` or ``"fcl"``; ``None``: the format the text's first
            keyword names (after blank lines and comments): ``Engine:`` FLL, ``[System]`` FIS,
            ``FUNCTION_BLOCK`` FCL.
        centroid: as :func:`load`.
        name: what errors call the text (they name it and the line).

    Raises:
        FuzzyError: the system is invalid (naming the line).
        ArgumentError: no ``format`` and a text that starts with none of the keywords, or an
            unknown ``format`` or ``centroid``.
    """
    if not isinstance(text, str):
        raise _fractrack.ArgumentError(f"text = {text!r}: expected the text of a system (a str)")
    return System(_fractrack.FuzzySystemCore.from_text(text, format, centroid, name))


# ---- building a system in code ------------------------------------------------------------


def _num(x: _Number) -> str:
    """A number as FLL writes it (shortest round-trip text; inf, -inf, nan)."""
    v = float(x)
    if _math.isnan(v):
        return "nan"
    if _math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(v)


_NAME = _re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")


def _name(what: str, name: str) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise _fractrack.ArgumentError(
            f"{what} = {name!r}: a name is a letter or _ followed by letters, digits, _ or ."
        )
    return name


class Term:
    """A membership function of fuzzylite's vocabulary: ``Term("Triangle", 0, 5, 10)``,
    ``Term("Bell", c, w, s)``, ``Term("Constant", 3.0)``, ``Term("Linear", c0, c1, …, k)``…
    (every term FLL names, the parameters in FLL's order). The helpers :func:`triangle`,
    :func:`trapezoid`, :func:`gaussian`, :func:`bell`, :func:`sigmoid`, :func:`constant` and
    :func:`linear` make the common ones. Checked when the system is built."""

    def __init__(self, kind: str, *params: _Number) -> None:
        self.kind = _name("term kind", kind)
        self.params = tuple(float(p) for p in params)

    def fll(self) -> str:
        return " ".join([self.kind, *(_num(p) for p in self.params)])

    def __repr__(self) -> str:
        return f"Term({self.kind!r}, {', '.join(_num(p) for p in self.params)})"


def triangle(a: _Number, b: _Number, c: _Number) -> Term:
    """Rises from ``a`` to 1 at ``b``, falls to ``c`` (scikit-fuzzy's ``trimf(x, [a, b, c])``)."""
    return Term("Triangle", a, b, c)


def trapezoid(a: _Number, b: _Number, c: _Number, d: _Number) -> Term:
    """Rises from ``a`` to 1 at ``b``, 1 until ``c``, falls to ``d`` (``trapmf``); ``-inf`` /
    ``inf`` ends make shoulders."""
    return Term("Trapezoid", a, b, c, d)


def gaussian(mean: _Number, sd: _Number) -> Term:
    """``exp(-(x - mean)² / (2 sd²))`` (scikit-fuzzy's ``gaussmf(x, mean, sigma)``)."""
    return Term("Gaussian", mean, sd)


def bell(center: _Number, width: _Number, slope: _Number) -> Term:
    """``1 / (1 + |(x - center)/width|^(2 slope))`` (scikit-fuzzy's ``gbellmf(x, a=width,
    b=slope, c=center)``)."""
    return Term("Bell", center, width, slope)


def sigmoid(inflection: _Number, slope: _Number) -> Term:
    """``1 / (1 + exp(-slope (x - inflection)))`` (scikit-fuzzy's ``sigmf(x, b, c)`` with
    ``b = inflection``, ``c = slope``)."""
    return Term("Sigmoid", inflection, slope)


def constant(value: _Number) -> Term:
    """A Takagi–Sugeno output term: the number ``value``."""
    return Term("Constant", value)


def linear(*coefficients: _Number) -> Term:
    """A Takagi–Sugeno output term ``c₀ x₀ + c₁ x₁ + … + k`` over the inputs, in order."""
    return Term("Linear", *coefficients)


class _Expr:
    """A rule antecedent: propositions joined with ``&`` (and), ``|`` (or)."""

    def __init__(self, text: str, atomic: bool) -> None:
        self._text = text
        self._atomic = atomic

    def _paren(self) -> str:
        return self._text if self._atomic else f"({self._text})"

    def __and__(self, other: "_Expr") -> "_Expr":
        return _Expr(f"{self._paren()} and {_expr(other)._paren()}", False)

    def __or__(self, other: "_Expr") -> "_Expr":
        return _Expr(f"{self._paren()} or {_expr(other)._paren()}", False)

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:
        return f"<fuzzy antecedent {self._text!r}>"


def _expr(x: _t.Any) -> _Expr:
    if not isinstance(x, _Expr):
        raise _fractrack.ArgumentError(f"{x!r}: not a proposition (variable[term]) nor & / | of them")
    return x


class _Prop(_Expr):
    """``variable is term`` (``variable[term]``); ``~`` negates it (``is not``)."""

    def __init__(self, var: "_Variable", term: str, negated: bool = False) -> None:
        self.var, self.term, self.negated = var, term, negated
        super().__init__(f"{var.name} is {'not ' if negated else ''}{term}", True)

    def __invert__(self) -> "_Prop":
        return _Prop(self.var, self.term, not self.negated)


class _Variable:
    def __init__(self, name: str, range: _t.Tuple[_Number, _Number], description: _t.Optional[str]) -> None:
        self.name = _name("variable", name)
        lo, hi = range
        self.range = (float(lo), float(hi))
        self.description = description
        self.terms: _t.Dict[str, Term] = {}

    def __setitem__(self, term: str, mf: Term) -> None:
        if not isinstance(mf, Term):
            raise _fractrack.ArgumentError(
                f"{self.name}[{term!r}] = {mf!r}: expected a Term (fuzzy.triangle(...), fuzzy.Term(kind, ...))"
            )
        self.terms[_name(f"{self.name}'s term", term)] = mf

    def __getitem__(self, term: str) -> _Prop:
        if term not in self.terms:
            raise _fractrack.ArgumentError(
                f"{self.name}[{term!r}]: no such term (its terms: {', '.join(self.terms) or 'none'})"
            )
        return _Prop(self, term)

    def _head(self, kind: str) -> _t.List[str]:
        lines = [f"{kind}: {self.name}"]
        if self.description:
            lines.append(f"  description: {' '.join(self.description.split())}")
        lines += ["  enabled: true", f"  range: {_num(self.range[0])} {_num(self.range[1])}"]
        return lines


class Input(_Variable):
    """An input variable: ``x = Input("quality", (0, 10)); x["poor"] = triangle(0, 0, 5)``
    (as scikit-fuzzy's ``Antecedent``, with a range instead of a sampled universe: the
    evaluation is not sampled). ``x["poor"]`` is then the proposition ``quality is poor``.

    Args:
        name: the variable's name.
        range: ``(min, max)``.
        terms: ``{name: Term}``, or set them one by one.
        lock_range: clamp inputs into the range (else evaluated as they are).
        description: text kept in the written file.
    """

    def __init__(
        self,
        name: str,
        range: _t.Tuple[_Number, _Number],
        terms: _t.Optional[_t.Mapping[str, Term]] = None,
        lock_range: bool = False,
        description: _t.Optional[str] = None,
    ) -> None:
        super().__init__(name, range, description)
        self.lock_range = bool(lock_range)
        for k, v in (terms or {}).items():
            self[k] = v

    def fll(self) -> str:
        lines = self._head("InputVariable")
        lines.append(f"  lock-range: {str(self.lock_range).lower()}")
        lines += [f"  term: {n} {t.fll()}" for n, t in self.terms.items()]
        return "\n".join(lines)


class Output(_Variable):
    """An output variable (as scikit-fuzzy's ``Consequent``): ``y = Output("tip", (0, 25));
    y["low"] = triangle(0, 0, 13)``.

    Args:
        name, range, terms, description: as :class:`Input`.
        defuzzifier: fuzzylite's class: ``"Centroid"`` (exact, by default), ``"Bisector"``,
            ``"MeanOfMaximum"``, ``"SmallestOfMaximum"``, ``"LargestOfMaximum"``,
            ``"WeightedAverage"``, ``"WeightedSum"`` (Takagi–Sugeno).
        resolution: the sampled defuzzifiers' resolution (FLL's ``Centroid 200``; the exact
            centroid ignores it unless ``centroid="fuzzylite"``).
        aggregation: the S-norm that joins the rules' implied sets (``"Maximum"``; ``None``
            for Takagi–Sugeno).
        default: the value when no rule fires (NaN).
        lock_previous: keep the previous value when no rule fires.
        lock_range: clamp the output into its range.
    """

    def __init__(
        self,
        name: str,
        range: _t.Tuple[_Number, _Number],
        terms: _t.Optional[_t.Mapping[str, Term]] = None,
        defuzzifier: str = "Centroid",
        resolution: _t.Optional[int] = None,
        aggregation: _t.Optional[str] = "Maximum",
        default: _Number = float("nan"),
        lock_previous: bool = False,
        lock_range: bool = False,
        description: _t.Optional[str] = None,
    ) -> None:
        super().__init__(name, range, description)
        self.defuzzifier = _name("defuzzifier", defuzzifier)
        self.resolution = resolution
        self.aggregation = None if aggregation is None else _name("aggregation", aggregation)
        self.default = float(default)
        self.lock_previous = bool(lock_previous)
        self.lock_range = bool(lock_range)
        for k, v in (terms or {}).items():
            self[k] = v

    def fll(self) -> str:
        lines = self._head("OutputVariable")
        lines.append(f"  lock-range: {str(self.lock_range).lower()}")
        lines.append(f"  aggregation: {self.aggregation or 'none'}")
        d = self.defuzzifier if self.resolution is None else f"{self.defuzzifier} {int(self.resolution)}"
        lines.append(f"  defuzzifier: {d}")
        lines.append(f"  default: {_num(self.default)}")
        lines.append(f"  lock-previous: {str(self.lock_previous).lower()}")
        lines += [f"  term: {n} {t.fll()}" for n, t in self.terms.items()]
        return "\n".join(lines)


class Rule:
    """A rule: ``Rule(quality["poor"] | service["poor"], tip["low"])`` (as scikit-fuzzy's
    ``ctrl.Rule``), several conclusions as a list, or FLL's text
    ``Rule("if quality is poor or service is poor then tip is low")``.

    Args:
        antecedent: propositions ``variable[term]`` joined with ``&`` (and), ``|`` (or), ``~``
            (not); or the whole rule as text (then no ``consequent``).
        consequent: ``output[term]`` or a list of them.
        weight: in [0, 1] (default 1).
    """

    def __init__(
        self,
        antecedent: _t.Union[_Expr, str],
        consequent: _t.Union[None, _Prop, _t.Sequence[_Prop]] = None,
        weight: _t.Optional[_Number] = None,
    ) -> None:
        if isinstance(antecedent, str):
            if consequent is not None:
                raise _fractrack.ArgumentError("Rule(text): the text holds the consequent; give none")
            text = " ".join(antecedent.split())
        else:
            if consequent is None:
                raise _fractrack.ArgumentError(f"Rule({antecedent}): a consequent is needed")
            cons = [consequent] if isinstance(consequent, _Prop) else list(consequent)
            for c in cons:
                if not isinstance(c, _Prop) or not isinstance(c.var, Output) or c.negated:
                    raise _fractrack.ArgumentError(
                        f"Rule({antecedent}): consequent {c!r} is not output[term]"
                    )
            text = f"if {_expr(antecedent)} then {' and '.join(str(c) for c in cons)}"
        if weight is not None:
            text += f" with {_num(weight)}"
        self.text = text

    def __repr__(self) -> str:
        return f"Rule({self.text!r})"


_BUILD = "<fractrack.fuzzy.build>"


def _fll_of(
    inputs: _t.Sequence[Input],
    outputs: _t.Sequence[Output],
    rules: _t.Sequence[_t.Union[Rule, str]],
    name: str,
    conjunction: _t.Optional[str],
    disjunction: _t.Optional[str],
    implication: _t.Optional[str],
    activation: str,
    description: _t.Optional[str],
) -> str:
    lines = [f"Engine: {_name('name', name)}"]
    if description:
        lines.append(f"  description: {' '.join(description.split())}")
    for kind, vs in (("inputs", inputs), ("outputs", outputs)):
        for v in vs:
            want = Input if kind == "inputs" else Output
            if not isinstance(v, want):
                raise _fractrack.ArgumentError(f"{kind}: {v!r} is not a fuzzy.{want.__name__}")
            lines.append(v.fll())
    lines += [
        "RuleBlock: rules",
        "  enabled: true",
        f"  conjunction: {conjunction or 'none'}",
        f"  disjunction: {disjunction or 'none'}",
        f"  implication: {implication or 'none'}",
        f"  activation: {activation}",
    ]
    for r in rules:
        lines.append(f"  rule: {(r if isinstance(r, Rule) else Rule(r)).text}")
    return "\n".join(lines) + "\n"


def build(
    inputs: _t.Sequence[Input],
    outputs: _t.Sequence[Output],
    rules: _t.Sequence[_t.Union[Rule, str]],
    name: str = "fuzzy",
    conjunction: _t.Optional[str] = "Minimum",
    disjunction: _t.Optional[str] = "Maximum",
    implication: _t.Optional[str] = "Minimum",
    activation: str = "General",
    description: _t.Optional[str] = None,
    centroid: _t.Optional[str] = None,
) -> System:
    """Builds a system in code: one rule block over ``inputs`` and ``outputs``.

    The defaults are Mamdani's min / max / min with the (exact) centroid, as scikit-fuzzy's
    ``ctrl.ControlSystem``. Norms and activation take fuzzylite's class names (``"Minimum"``,
    ``"AlgebraicProduct"``, ``"Maximum"``, ``"AlgebraicSum"``, …; ``None`` for none, as a
    Takagi–Sugeno system's implication). The system is written as FLL (``.to_fll()`` gives
    it back) and read by the reader files go through, so a system built here equals the same
    system loaded from FLL.

    Raises:
        FuzzyError: what the reader refuses (an unknown term kind, a rule naming an unknown
            term, …), naming the FLL line.
        ArgumentError: a name that is not one, a variable that is not an Input / Output.
    """
    text = _fll_of(inputs, outputs, rules, name, conjunction, disjunction, implication, activation, description)
    try:
        return loads(text, format="fll", centroid=centroid, name=_BUILD)
    except _fractrack.FuzzyError as e:
        # name the generated line: the user never saw the FLL text
        m = _re.search(r"line (\d+)", str(e))
        lines = text.splitlines()
        if m and 1 <= int(m.group(1)) <= len(lines):
            raise _fractrack.FuzzyError(f"{e} (in `{lines[int(m.group(1)) - 1].strip()}`)") from None
        raise
