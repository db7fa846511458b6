"""Known, distinct values for every field of a message (every byte of the payload is checked)."""
from tests.px4dds.msg_fields import fields


def _value(elem: str, i: int):
    if elem == "bool":
        return i % 3 != 1
    if elem == "uint8":
        return (37 * i + 11) % 251 + 1
    if elem == "int8":
        return -((7 * i) % 120) - 1
    if elem == "uint16":
        return 40000 + 13 * i
    if elem == "int16":
        return -20000 - i
    if elem == "uint32":
        return 3_000_000_000 + 101 * i
    if elem == "int32":
        return -1_000_000 - 7 * i
    if elem == "uint64":
        return (1 << 40) + 1_000_003 * i
    if elem == "int64":
        return -(1 << 40) - i
    if elem == "float32":
        return (i + 0.25) * (-1.0 if i % 2 else 1.0)  # exact in float32
    if elem == "float64":
        return 47.397742 + i * 1e-7
    raise ValueError(elem)


def known_values(message: str) -> dict:
    """Field name -> a value no other field has (arrays: distinct per element)."""
    values, k = {}, 0
    for name, elem, count in fields(message):
        if count == 1:
            values[name] = _value(elem, k)
            k += 1
        else:
            values[name] = [_value(elem, k + j) for j in range(count)]
            k += count
    return values
