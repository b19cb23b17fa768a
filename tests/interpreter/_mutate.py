"""Program mutations for the fuzz tests of both dialects."""

from __future__ import annotations

import numpy as np


def mutate(text: str, rng: np.random.Generator, tokens: list[str]) -> str:
    """One random mutation: delete, repeat or swap lines, cut the text, or splice tokens."""
    lines = text.splitlines(True)
    op = rng.integers(6)
    if op == 0 and len(lines) > 1:                       # delete a line
        del lines[rng.integers(len(lines))]
    elif op == 1:                                        # duplicate a line
        i = rng.integers(len(lines))
        lines.insert(i, lines[i])
    elif op == 2 and len(lines) > 1:                     # swap two lines
        i, j = rng.integers(len(lines), size=2)
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:                                        # truncate
        return text[: rng.integers(len(text) + 1)]
    else:                                                # replace or insert tokens
        out = "".join(lines)
        for _ in range(rng.integers(1, 4)):
            i = int(rng.integers(len(out) + 1))
            tok = tokens[rng.integers(len(tokens))]
            out = out[:i] + tok + out[i + (op == 4):]
        return out
    return "".join(lines)
