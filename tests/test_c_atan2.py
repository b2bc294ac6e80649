"""The generated C's own atan2 (templates/c/solver.c.j2) against libm: accuracy, signed zeros,
axes, NaN."""

from __future__ import annotations

import os
import subprocess

from conftest import ROOT

DRIVER = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#define IKGEN_PI 3.14159265358979323846
%s
int main(void) {
    double worst = 0.0;
    unsigned long s = 12345;
    for (long i = 0; i < 3000000; ++i) {
        double v[2];
        for (int k = 0; k < 2; ++k) {
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            v[k] = ((double)(s >> 11) / 9007199254740992.0) * 2.0 - 1.0;
        }
        if (i %% 4 == 1) v[0] *= 1e-12;
        if (i %% 4 == 2) v[1] *= 1e-12;
        double e = fabs(ikgen_atan2_(v[0], v[1]) - atan2(v[0], v[1]));
        if (e > worst) worst = e;
    }
    printf("%%.3e\n", worst);
    double sp[][2] = {{0,1},{1,0},{0,-1},{-0.0,-1},{-1,0},{1,1},{-1,-1},{0,0},{-0.0,0},{0,-0.0},{-0.0,-0.0},
                      {1e-300,1},{1,-1e-300},{0.5,-0.5},{-2,1e-17}};
    int bad = 0;
    for (int k = 0; k < 15; ++k) {
        double a = ikgen_atan2_(sp[k][0], sp[k][1]), b = atan2(sp[k][0], sp[k][1]);
        if (fabs(a - b) > 5e-16 || signbit(a) != signbit(b)) { printf("bad %%g %%g: %%.17g %%.17g\n", sp[k][0], sp[k][1], a, b); bad = 1; }
    }
    if (!isnan(ikgen_atan2_(NAN, 1.0)) || !isnan(ikgen_atan2_(1.0, NAN))) bad = 1;
    return bad;
}
"""


def test_c_atan2_matches_libm(tmp_path):
    with open(os.path.join(ROOT, "templates", "c", "solver.c.j2"), encoding="utf-8") as fh:
        text = fh.read()
    start = text.index("#if defined(__GNUC__)", text.index("#define IKGEN_ATAN2_DEFINED_"))
    body = text[start:text.index("#endif", text.index("double ikgen_atan2_(", start))]
    src = tmp_path / "at.c"
    src.write_text(DRIVER % body)
    exe = tmp_path / "at"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", str(exe), str(src), "-lm"],
                   check=True)
    res = subprocess.run([str(exe)], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout
    assert float(res.stdout.split()[0]) <= 5e-16
