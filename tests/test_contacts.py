"""Sampling contacts and enumerating pairs."""

from __future__ import annotations

import numpy as np
import pytest

from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts, shapes


def test_samples_never_sit_on_a_corner():
    for name in ("square", "paper-quadrangle", "comb", "star"):
        sh = shapes.builtin(name)
        for n in (4, 8, 12, 40, 200):
            for offset in (0.0, 0.5):
                c = contacts.sample(sh, n, offset=offset)
                assert not sh.is_corner(c.s).any(), (name, n, offset)
                assert sh.corner_distance(c.s).min() > 0


def test_sample_positions_and_normals_come_from_the_shape():
    sh = shapes.builtin("ellipse")
    c = contacts.sample(sh, 16)
    assert c.p == pytest.approx(sh.point(c.s))
    assert np.linalg.norm(c.n, axis=1) == pytest.approx(np.ones(16))


def test_at_flags_corners():
    sh = shapes.builtin("paper-quadrangle")
    c = contacts.at(sh, [0.0, 6.000030584, 7.62])
    assert c.corner.tolist() == [False, True, False]


def test_all_pairs_are_the_ordered_off_diagonal_pairs():
    n = 7
    i, j = contacts.all_pairs(n)
    expected = [(a, b) for a in range(n) for b in range(n) if a != b]
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == expected
    # Chunks concatenate to the whole.
    parts = [contacts.all_pairs(n, k, k + 5) for k in range(0, n * (n - 1), 5)]
    assert np.concatenate([p[0] for p in parts]).tolist() == i.tolist()
    assert np.concatenate([p[1] for p in parts]).tolist() == j.tolist()


def test_bad_sample_count():
    with pytest.raises(InputError, match="positive integer"):
        contacts.sample(shapes.builtin("square"), 0)
