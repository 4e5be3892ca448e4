"""The one compiled part of dimerviz: ``dimerviz._kernels`` (csrc/kernels.cc with the voro++ in csrc/voro++).

Everything else is declared in pyproject.toml. The library is loaded with ctypes by dimerviz/native.py,
which says why it exists (docs/performance.md has the measurements). It needs a C++11 compiler.
``-ffp-contract=off``: no fused multiply-adds, so a distance rounds as numpy's and cKDTree's do.
``-fvisibility=hidden``: only the kernels' entry points are exported. LAMMPS' library carries a voro++ of
its own (the VORONOI package), loaded into the same process by ``dimerviz pour`` and the tests; with
voro++'s symbols exported, ours bound to LAMMPS' copy, whose classes differ, and voro++ crashed.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "dimerviz._kernels",
            sources=["csrc/kernels.cc", "csrc/voro++/voro++.cc"],
            include_dirs=["csrc/voro++"],
            language="c++",
            extra_compile_args=["-std=c++11", "-O3", "-ffp-contract=off", "-pthread", "-fvisibility=hidden"],
            extra_link_args=["-pthread", "-fvisibility=hidden"],
        )
    ]
)
