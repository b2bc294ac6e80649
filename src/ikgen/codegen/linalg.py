"""The C linear-algebra kernels a generated solver includes (templates/c/linalg.c.j2).

    text = c_linalg(["qep_roots", "null_left"])   # those routines and every routine they call

The template holds one guarded block per C routine (`ikgen_la_<part>`; a trailing underscore marks an
internal helper). A solver emits only what it calls, so strict `-Wall -Werror` builds see no unused static
function. The algorithms, their limits and measured accuracy are in docs/linalg.md.
"""

from __future__ import annotations

from collections.abc import Iterable

from .render import render

# routine -> the routines it calls, in template order (the order the blocks must appear in)
DEPENDS: dict[str, tuple[str, ...]] = {
    "finite_": (),
    "nrm2_": (),
    "hyp_": (),
    "norm1": (),
    "lu": (),
    "lu_solve": (),
    "lu_solve_t": (),
    "lu_det": (),
    "lu_rcond": ("lu_solve", "lu_solve_t"),
    "qr": ("nrm2_", "hyp_"),
    "qr_qt": (),
    "qr_q": (),
    "null_left": ("finite_", "qr", "qr_q"),
    "null_right": ("null_left",),
    "lstsq": ("finite_", "qr", "qr_qt"),
    "balance_": (),
    "hessenberg_": ("nrm2_", "hyp_"),
    "eig2_": (),
    "hqr": ("finite_", "eig2_"),
    "eig": ("finite_", "balance_", "hessenberg_", "hqr"),
    "null_vec_": ("finite_", "norm1", "lu", "lu_solve", "lu_solve_t"),
    "null_vec": ("finite_", "null_vec_"),
    "eigvec": ("finite_", "null_vec_"),
    "resolve_": (),
    "sort_roots_": (),
    "companion_": ("balance_", "hqr"),
    "poly_roots": ("finite_", "companion_", "resolve_", "sort_roots_"),
    "trig_fn_": (),
    "trig_cands_": ("trig_fn_", "companion_"),
    "trig_roots": ("finite_", "trig_cands_", "resolve_", "sort_roots_"),
    "qep_eval": (),
    "qep_core_": ("norm1", "lu", "lu_det", "lu_rcond", "resolve_", "null_vec_", "null_right"),
    "qep_roots": ("finite_", "norm1", "nrm2_", "lu", "lu_solve", "lu_rcond", "eig", "qep_core_"),
    "qep_roots_det": ("finite_", "norm1", "lu", "lu_det", "trig_fn_", "trig_cands_", "resolve_", "qep_core_",
                      "qep_roots"),
}
PUBLIC: tuple[str, ...] = tuple(p for p in DEPENDS if not p.endswith("_"))


def closure(wanted: Iterable[str]) -> tuple[str, ...]:
    """The routines `wanted` and everything they call, in template order.

    Args:
        wanted: routine names without the `ikgen_la_` prefix (keys of DEPENDS).

    Returns:
        The names, sorted as the template defines them.
    """
    todo, seen = list(wanted), set()
    while todo:
        part = todo.pop()
        if part not in DEPENDS:
            raise ValueError(f"unknown linear-algebra routine {part!r}; known: {', '.join(DEPENDS)}")
        if part not in seen:
            seen.add(part)
            todo.extend(DEPENDS[part])
    return tuple(p for p in DEPENDS if p in seen)


def c_linalg(wanted: Iterable[str]) -> str:
    """C text of the routines `wanted` and the routines they call (static functions, `ikgen_la_` prefix)."""
    return render("c/linalg.c.j2", dict(parts=frozenset(closure(wanted))))
