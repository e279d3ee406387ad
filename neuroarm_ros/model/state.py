# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The packed state of the coupled system: 25 simultaneous ODEs (Sec. 3).

One home for the layout: q (3, Eq. 1), qd (3, Eq. 1), a (8, Eq. 6), u (3, Eq. 10*),
v (8, Eq. 13). The reference solver, the compiled kernel and the pipeline use these names
and offsets instead of writing the slices again.
"""

from __future__ import annotations

__all__ = ['A', 'FIELDS', 'OFFSETS', 'Q', 'QD', 'SIZE', 'U', 'V']

#: (name, length) of each block of the packed vector, in order.
FIELDS = (('q', 3), ('qd', 3), ('a', 8), ('u', 3), ('v', 8))


def _offsets() -> dict[str, int]:
    out, at = {}, 0
    for name, n in FIELDS:
        out[name] = at
        at += n
    return out


#: Offset of each block in the packed vector.
OFFSETS = _offsets()
#: Length of the packed vector (25).
SIZE = sum(n for _, n in FIELDS)

Q, QD, A, U, V = (slice(OFFSETS[name], OFFSETS[name] + n) for name, n in FIELDS)
