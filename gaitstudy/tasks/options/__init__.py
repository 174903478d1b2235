"""Typed task options: one frozen pydantic model per task (unknown keys rejected everywhere).

These modules import neither CasADi nor a task's solver, so ``gaitstudy validate`` checks options
quickly; a task's ``solve`` parses its options through the same model (:func:`parse`), so whatever
validate accepts, the task accepts.  The field descriptions of the models are the options reference:
``gait.GaitOptions``, ``reaching.ReachingOptions``, ``pendulum.SwingupOptions`` and
``pendulum.MuscleOptions``.

Numbers are strict: a bool or a string is not a number, an integer field refuses 12.5 and 12.0,
NaN and infinity are refused.  A list where the model has a fixed-length tuple is accepted.
Every number has a range (in its description): the sign its meaning needs, and limits orders of
magnitude beyond any plausible value, so nothing reaches numpy, CasADi or IPOPT that they cannot take
(a Python float squared beyond 1.3e154 raises OverflowError, a divisor that underflows to 0 raises
ZeroDivisionError, IPOPT reads a bound of 1e19 as none and refuses integer options beyond 2**31 - 1).
"""

from __future__ import annotations

from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, Strict, ValidationError

from ..base import TaskError

#: IPOPT iteration limit of every task (max_iter), a guard against typos such as 3000000.
MAX_ITER = 100_000
#: Largest bound of a feedback gain (an NLP variable bound; IPOPT reads 1e19 as no bound).
MAX_GAIN = 1e6

Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
Positive = Annotated[Number, Field(gt=0)]
NonNegative = Annotated[Number, Field(ge=0)]
Integer = Annotated[int, Strict()]
Iterations = Annotated[Integer, Field(ge=1, le=MAX_ITER)]
#: An IPOPT tolerance (tol, constr_viol_tol): above 1 any start would pass.
Tolerance = Annotated[Positive, Field(le=1)]
#: IPOPT's initial barrier parameter mu_init (IPOPT's default 0.1).
MuInit = Annotated[Positive, Field(le=1000)]
Gain = Annotated[NonNegative, Field(le=MAX_GAIN)]
Flag = Annotated[bool, Strict()]


def none_is_empty(value):
    """An empty YAML section (``contact:``) means the defaults."""
    return {} if value is None else value

Model = TypeVar("Model", bound=BaseModel)


class Section(BaseModel):
    """Base of every options model and section: unknown keys are errors, instances are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class RuleError(ValueError):
    """A cross-field rule broken inside a model validator; ``loc`` is the field it names, relative to
    the model that raised it (pydantic reports the model's own location, :func:`issues` adds loc)."""

    def __init__(self, loc: tuple, message: str):
        super().__init__(message)
        self.loc = tuple(loc)
        self.message = message


class OptionsError(TaskError):
    """Task options refused by the task's model; ``issues`` is a list of (field path tuple, message),
    the path relative to the options (``("problem", "nodes")``)."""

    def __init__(self, issues: list[tuple[tuple, str]]):
        self.issues = issues
        super().__init__("; ".join(f"{dotted(loc)}: {msg}" for loc, msg in issues))


def dotted(loc: tuple) -> str:
    """("problem", "bounds", 0) -> 'options.problem.bounds.0'."""
    return ".".join(["options", *(str(p) for p in loc)])


def issues(exc: ValidationError) -> list[tuple[tuple, str]]:
    """(field path, message) of every error, a RuleError's own field appended to its model's path;
    dict-key markers ('[key]') are dropped so the path names the key itself."""
    out = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if p != "[key]")
        cause = (err.get("ctx") or {}).get("error")
        if isinstance(cause, RuleError):
            out.append((loc + cause.loc, cause.message))
            continue
        msg, kind = err["msg"], err["type"]
        if kind in _EXPECTED:
            msg = f"expected {_EXPECTED[kind]}, got {_kind(err['input'])}"
        elif kind == "extra_forbidden":
            msg = f"unknown field; allowed: {', '.join(_allowed(exc.title, loc))}"
        elif kind == "value_error":
            msg = msg.removeprefix("Value error, ")
        out.append((loc, msg))
    return out


_EXPECTED = {"tuple_type": "a list", "list_type": "a list", "dict_type": "a mapping", "model_type": "a mapping",
             "int_type": "an integer", "float_type": "a number", "bool_type": "true or false"}


def _kind(value) -> str:
    """How an offending YAML value reads: 'a string ('tiny')', 'a bool', 'the number 12.5'."""
    if isinstance(value, bool):
        return f"a bool ({str(value).lower()})"
    if isinstance(value, (int, float)):
        return f"the number {value!r}"
    if isinstance(value, str):
        return f"a string ({value!r})"
    names = {dict: "a mapping", list: "a list", type(None): "null"}
    return names.get(type(value), type(value).__name__)


_MODELS: dict[str, type[BaseModel]] = {}


def _allowed(title: str, loc: tuple) -> list[str]:
    """Field names of the model section at loc[:-1] of the options model called ``title``."""
    model = _MODELS.get(title)
    for part in loc[:-1]:
        field = model.model_fields.get(part) if model is not None else None
        model = _section_type(field.annotation) if field is not None else None
    return sorted(model.model_fields) if model is not None else []


def _section_type(annotation):
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):  # Optional[Section]
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
    return None


def register(model: type[Model]) -> type[Model]:
    """Class decorator for a task's top-level options model (names the allowed keys in messages)."""
    _MODELS[model.__name__] = model
    return model


def parse(model: type[Model], options: Any) -> Model:
    """``options`` (plain JSON data, None for none) validated by ``model``; OptionsError otherwise."""
    try:
        return model.model_validate({} if options is None else options)
    except ValidationError as exc:
        raise OptionsError(issues(exc)) from None
