"""An independent decoder of mimic's wire protocol, written from fmu-spec/wire.md alone.

Standard library only. `decode(data, kind)` turns the bytes of one message (`kind` is
"request" or "reply") into the JSON form that fmu-spec/wire/vectors.json uses: structs
are dicts keyed by field name, a unit variant is its name, any other variant is a
one-key dict {variant: content}, None is None, newtypes are their inner value.

Every refusal raises a subclass of `WireError` that says what and where.
"""

import struct

PROTOCOL_VERSION = 2
MAX_MESSAGE_LEN = 16 * 1024 * 1024


class WireError(ValueError):
    """Any message this decoder refuses."""


class Malformed(WireError):
    """Truncated, an unknown tag, a bad bool or Option byte, or invalid UTF-8."""


class VersionMismatch(WireError):
    """Bytes 0..4 carry another protocol version."""

    def __init__(self, ours, theirs):
        super().__init__(f"protocol version mismatch: we speak version {ours}, the peer sent version {theirs}")
        self.ours = ours
        self.theirs = theirs


class TooLarge(WireError):
    """The message exceeds 16 MiB."""


class Trailing(WireError):
    """A complete message was followed by more bytes."""


# --- schema (fmu-spec/wire.md, "Request", "Reply", "Shared types") -------------------
# A type is one of the primitive names below, ("option", T), ("vec", T),
# ("struct", [(field, T), ...]) or ("enum", name, [(variant, content), ...]) where
# content is None (unit variant), ("newtype", T) or ("fields", [(field, T), ...]).

U32, U64, I64, F64, BOOL, STRING, BYTES = "u32", "u64", "i64", "f64", "bool", "string", "bytes"


def option(t):
    return ("option", t)


def vec(t):
    return ("vec", t)


def struct_(*fields):
    return ("struct", list(fields))


def enum(name, *variants):
    return ("enum", name, list(variants))


def unit_enum(name, *names):
    return enum(name, *[(n, None) for n in names])


TYPED_REFS = struct_(("f64", vec(U32)), ("i64", vec(U32)), ("bool", vec(U32)), ("str", vec(U32)), ("bytes", vec(U32)))
TYPED_VALUES = struct_(
    ("f64", vec(F64)), ("i64", vec(I64)), ("bool", vec(BOOL)), ("str", vec(STRING)), ("bytes", vec(BYTES))
)
ASSIGN = struct_(("refs", TYPED_REFS), ("values", TYPED_VALUES))
OUTCOME = enum("Outcome", ("Complete", None), ("EarlyReturn", ("fields", [("t_ns", U64)])),
               ("Discard", ("fields", [("t_ns", U64)])), ("Terminate", ("fields", [("t_ns", U64)])))
STATUS = unit_enum("Status", "Ok", "Warning", "Discard", "Error", "Fatal")

VAR_TYPE = unit_enum("VarType", "F64", "I64", "Bool", "Str", "Bytes")
CAUSALITY = unit_enum("Causality", "Parameter", "CalculatedParameter", "StructuralParameter", "Input", "Output", "Local")
VARIABILITY = unit_enum("Variability", "Constant", "Fixed", "Tunable", "Discrete", "Continuous")
INITIAL = unit_enum("Initial", "Exact", "Approx", "Calculated")
VALUE = enum("Value", ("F64", ("newtype", vec(F64))), ("I64", ("newtype", vec(I64))), ("Bool", ("newtype", vec(BOOL))),
             ("Str", ("newtype", vec(STRING))), ("Bytes", ("newtype", vec(BYTES))))
CAPABILITIES = struct_(("can_get_and_set_state", BOOL), ("can_serialize_state", BOOL),
                       ("can_handle_variable_step_size", BOOL), ("can_return_early", BOOL))
VARIABLE = struct_(
    ("name", STRING), ("vr", U32), ("ty", VAR_TYPE), ("dims", vec(U64)), ("causality", CAUSALITY),
    ("variability", VARIABILITY), ("initial", option(INITIAL)), ("start", option(VALUE)), ("unit", option(STRING)),
    ("min", option(F64)), ("max", option(F64)), ("description", option(STRING)), ("depends_on", vec(U32)),
)
MODEL_DESCRIPTION = struct_(
    ("model_name", STRING), ("description", STRING), ("instantiation_token", STRING), ("capabilities", CAPABILITIES),
    ("variables", vec(VARIABLE)), ("default_step_ns", option(U64)),
)

REQUEST = enum(
    "Request",
    ("Hello", ("fields", [("protocol_version", U32), ("system", STRING), ("unit", STRING), ("run", STRING)])),
    ("Describe", None),
    ("EnterInitialization", ("fields", [("start_ns", U64), ("stop_ns", option(U64)), ("tolerance", option(F64)),
                                        ("early_return_allowed", BOOL)])),
    ("ExitInitialization", None),
    ("Get", ("newtype", TYPED_REFS)),
    ("Set", ("newtype", ASSIGN)),
    ("Step", ("fields", [("inputs", ASSIGN), ("t_ns", U64), ("dt_ns", U64), ("outputs", TYPED_REFS)])),
    ("SaveState", ("fields", [("slot", U32)])),
    ("RestoreState", ("fields", [("slot", U32)])),
    ("SerializeState", ("fields", [("slot", U32)])),
    ("DeserializeState", ("fields", [("slot", U32), ("bytes", BYTES)])),
    ("Terminate", None),
)

REPLY = enum(
    "Reply",
    ("Hello", ("fields", [("protocol_version", U32), ("description", MODEL_DESCRIPTION)])),
    ("Description", ("newtype", MODEL_DESCRIPTION)),
    ("Ok", None),
    ("Values", ("newtype", TYPED_VALUES)),
    ("StepDone", ("fields", [("outcome", OUTCOME), ("outputs", TYPED_VALUES)])),
    ("State", ("newtype", BYTES)),
    ("Error", ("fields", [("status", STATUS), ("message", STRING)])),
)

BODIES = {"request": REQUEST, "reply": REPLY}


# --- reader ---------------------------------------------------------------------------

class _Reader:
    """Reads little-endian fixed-width values from a byte string, refusing truncation."""

    def __init__(self, data):
        self.data = data
        self.pos = 0

    def remaining(self):
        return len(self.data) - self.pos

    def take(self, n, what):
        if n > self.remaining():
            raise Malformed(f"truncated: {what} needs {n} bytes at offset {self.pos}, only {self.remaining()} left")
        chunk = self.data[self.pos:self.pos + n]
        self.pos += n
        return chunk

    def unpack(self, fmt, size, what):
        return struct.unpack(fmt, self.take(size, what))[0]

    def length(self, what):
        """A u64 length prefix, refused when it claims more elements than bytes remain
        (every element of every type in the protocol takes at least one byte)."""
        at = self.pos
        n = self.unpack("<Q", 8, f"length of {what}")
        if n > self.remaining():
            raise Malformed(f"truncated: {what} at offset {at} claims {n} elements, only {self.remaining()} bytes left")
        return n


def _read(r, t, path):
    """Reads one value of schema type `t`; `path` names it in error messages."""
    if t == U32:
        return r.unpack("<I", 4, path)
    if t == U64:
        return r.unpack("<Q", 8, path)
    if t == I64:
        return r.unpack("<q", 8, path)
    if t == F64:
        return r.unpack("<d", 8, path)
    if t == BOOL:
        at = r.pos
        b = r.take(1, path)[0]
        if b > 1:
            raise Malformed(f"{path} at offset {at}: bool byte {b:#04x} is neither 0 nor 1")
        return b == 1
    if t == STRING:
        n = r.length(path)
        at = r.pos
        raw = r.take(n, path)
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError as e:
            raise Malformed(f"{path} at offset {at}: string is not UTF-8 ({e.reason})") from None
    if t == BYTES:
        return list(r.take(r.length(path), path))
    kind = t[0]
    if kind == "option":
        at = r.pos
        tag = r.take(1, f"Option tag of {path}")[0]
        if tag == 0:
            return None
        if tag == 1:
            return _read(r, t[1], path)
        raise Malformed(f"{path} at offset {at}: Option tag {tag} is neither 0 nor 1")
    if kind == "vec":
        return [_read(r, t[1], f"{path}[{i}]") for i in range(r.length(path))]
    if kind == "struct":
        return {name: _read(r, ft, f"{path}.{name}") for name, ft in t[1]}
    if kind == "enum":
        _, name, variants = t
        at = r.pos
        tag = r.unpack("<I", 4, f"{name} tag of {path}")
        if tag >= len(variants):
            raise Malformed(f"{path} at offset {at}: tag {tag} is not a variant of {name} (0..{len(variants) - 1})")
        vname, content = variants[tag]
        if content is None:
            return vname
        if content[0] == "newtype":
            return {vname: _read(r, content[1], f"{path}.{vname}")}
        return {vname: {f: _read(r, ft, f"{path}.{vname}.{f}") for f, ft in content[1]}}
    raise AssertionError(f"unknown schema type {t!r}")


def peek_header(data):
    """(protocol_version, request_id) from bytes 0..12, or None when shorter."""
    if len(data) < 12:
        return None
    return struct.unpack_from("<IQ", data, 0)


def decode(data, kind):
    """Decodes one complete message; `kind` is "request" or "reply"."""
    data = bytes(data)
    body = BODIES[kind]
    if len(data) > MAX_MESSAGE_LEN:
        raise TooLarge(f"message of {len(data)} bytes exceeds the {MAX_MESSAGE_LEN}-byte limit")
    if len(data) < 4:
        raise Malformed(f"malformed {kind} message: {len(data)} bytes, shorter than the 4-byte protocol version")
    theirs = struct.unpack_from("<I", data, 0)[0]
    if theirs != PROTOCOL_VERSION:
        raise VersionMismatch(PROTOCOL_VERSION, theirs)
    r = _Reader(data)
    try:
        value = {
            "protocol_version": _read(r, U32, "protocol_version"),
            "request_id": _read(r, U64, "request_id"),
            "body": _read(r, body, "body"),
        }
    except Malformed as e:
        raise Malformed(f"malformed {kind} message: {e}") from None
    if r.pos != len(data):
        raise Trailing(f"{kind} message ends after {r.pos} of {len(data)} bytes: {len(data) - r.pos} trailing bytes")
    return value
