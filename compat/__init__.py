"""The one bridge between dolfinx releases (0.5.2 on Debian 12, 0.9.0 on Debian 13).

Every difference between releases is decided here by detecting a feature, never
by parsing a version string.  The rest of rotblade calls these functions only.
"""
if __name__ != "rotblade.compat":    # one name per module: the checkout's folders are mapped into the rotblade package
    raise ImportError(f"import rotblade.compat, not {__name__}")

import contextlib
import inspect
import logging

import numpy as np
import ufl
import dolfinx
import dolfinx.fem
import dolfinx.fem.petsc
import dolfinx.mesh
from petsc4py import PETSc

_FORM_PARAMS = inspect.signature(dolfinx.fem.form).parameters
#: 0.9 calls them form_compiler_options / jit_options, 0.5 form_compiler_params / jit_params
_FC_KEY = "form_compiler_options" if "form_compiler_options" in _FORM_PARAMS else "form_compiler_params"
_JIT_KEY = "jit_options" if "jit_options" in _FORM_PARAMS else "jit_params"


class _BelowWarning(logging.Filter):
    def filter(self, record):
        return record.levelno >= logging.WARNING


#: Loggers the JIT writes its build log to: ffcx's own, and the root logger, where cffi's
#: distutils/setuptools build logs every compiler command line at INFO.
_JIT_LOGGERS = ("", "ffcx", "distutils")


@contextlib.contextmanager
def quiet_jit():
    """Keep the JIT's compiler log off the terminal; warnings and errors still pass.

    On a cache miss ffcx compiles the generated C with cffi, which runs distutils with
    verbose=1: distutils.log.set_verbosity sets the *root logger's level* to INFO for the
    build and logs each `gcc ...` line there (ffcx has put a stderr handler on the root
    logger with logging.basicConfig).  Raising the root level beforehand is undone by that
    call, so a filter (which set_verbosity does not touch) drops the records below WARNING
    logged on these loggers while the block runs.  Every rotblade call into dolfinx that
    can JIT-compile (forms, and in dolfinx 0.5 function spaces' elements and dofmaps)
    runs inside this; also usable as a decorator.
    """
    f = _BelowWarning()              # one instance per entry: nested blocks remove only their own
    loggers = [logging.getLogger(n) for n in _JIT_LOGGERS]
    for lg in loggers:
        lg.addFilter(f)
    try:
        yield
    finally:
        for lg in loggers:
            lg.removeFilter(f)


def versions():
    """Library versions, for results.json."""
    import basix
    import slepc4py
    import petsc4py
    return {
        "dolfinx": dolfinx.__version__,
        "basix": basix.__version__,
        "ufl": getattr(ufl, "__version__", "unknown"),
        "petsc": ".".join(map(str, PETSc.Sys.getVersion())),
        "petsc4py": petsc4py.__version__,
        "slepc4py": slepc4py.__version__,
        "numpy": np.__version__,
    }


def ufl_vector_element(cell, degree, dim=3, family="Lagrange"):
    """A vector Lagrange element for abstract UFL meshes (tests of forms/ without a dolfinx mesh).

    UFL 2022 (dolfinx 0.5) has ufl.VectorElement; UFL 2024 (dolfinx 0.9) takes basix.ufl elements.
    """
    try:
        import basix.ufl
        return basix.ufl.element(family, cell, degree, shape=(dim,))
    except ImportError:
        return ufl.VectorElement(family, getattr(ufl, cell), degree, dim=dim)


def _coordinates_as_compiled(mesh):
    """The mesh's UFL coordinate element made what FFCx compiles it as, before any form exists.

    Why: FFCx 0.5 (Debian 12), analysing a form to compile it, replaces the coordinate element of the form's
    mesh, in place, by its "equispaced" variant (ffcx/analysis.py, _analyze_form) — the mesh every other form
    of the model shares.  A form's signature, the JIT cache's key, contains that element, so it depended on
    whether some form of the mesh had been compiled before (a cache miss) or not (a hit): the twisted
    plate's tangent came out with one signature in a cold run and another in a warm one, and compiled again
    (60 s), and the cache filled with copies.  Done here the replacement is a no-op there, and the kernels are
    the ones FFCx generated anyway.  FFCx 0.9 (Debian 13, basix elements) does nothing of the kind: no-op."""
    domain = mesh.ufl_domain()
    element = domain.ufl_coordinate_element()
    sub = getattr(element, "_sub_element", None)
    if sub is not None and getattr(sub, "_variant", "set") is None:
        domain._ufl_coordinate_element = ufl.VectorElement(ufl.FiniteElement(
            element.family(), element.cell(), element.degree(), element.quadrature_scheme(), variant="equispaced"))
    return mesh


def jit_analysis(form):
    """FFCx's analysis of a UFL form, as dolfinx's JIT runs it before generating code, without compiling (the
    test of _coordinates_as_compiled)."""
    import ffcx.analysis
    try:
        import ffcx.parameters                                   # FFCx 0.5: its parameters
        return ffcx.analysis.analyze_ufl_objects([form], ffcx.parameters.get_parameters())
    except ImportError:                                          # FFCx 0.9: the scalar type
        return ffcx.analysis.analyze_ufl_objects([form], PETSc.ScalarType)


@quiet_jit()
def box_mesh(comm, corners, cells):
    """A hexahedral box mesh."""
    return _coordinates_as_compiled(dolfinx.mesh.create_box(
        comm, [np.asarray(c, dtype=float) for c in corners], list(cells), cell_type=dolfinx.mesh.CellType.hexahedron))


@quiet_jit()
def rectangle_mesh(comm, corners, cells):
    """A quadrilateral mesh of the rectangle with corners (x0, y0), (x1, y1) (geometric dimension 2)."""
    return _coordinates_as_compiled(dolfinx.mesh.create_rectangle(
        comm, [np.asarray(c, dtype=float) for c in corners], list(cells),
        cell_type=dolfinx.mesh.CellType.quadrilateral))


@quiet_jit()
def vector_space(mesh, degree, family="Lagrange", dim=None):
    """Vector-valued Lagrange space with `dim` components (default: the mesh's geometric dimension)."""
    dim = int(dim or mesh.geometry.dim)
    if hasattr(dolfinx.fem, "functionspace"):
        return dolfinx.fem.functionspace(mesh, (family, degree, (dim,)))
    return dolfinx.fem.VectorFunctionSpace(mesh, (family, degree), dim=dim)


#: seconds a process waits for another process's compile of the same form before giving up.  dolfinx's
#: default, 10 s, is shorter than one compile of the twisted plate's tangent (≈ 60 s, 1.4 MB of C): a second
#: worker on a cold cache (batch workers, CI's first run) failed with "JIT compilation timed out"
JIT_TIMEOUT = 900
#: the C compiler's flags for the generated kernels.  dolfinx's default is -O2; -O3 (portable, and no
#: reassociation of floating-point sums, so the same numbers) assembles the solid's tangent in 0.74 × the
#: time (Q2 80×4×1: 100 → 74 ms, of which 41–43 ms is the kernel, the rest the insertion: CellAssembler)
JIT_COMPILE_ARGS = ("-O3", "-g0")
#: a partial compile (the generated .c without its .c.cached mark) older than this was left by a killed
#: run: no compile takes half an hour, and waiting on it would only time out
STALE_COMPILE_SECONDS = 1800


def _jit_cache_dir():
    import dolfinx.jit
    get = getattr(dolfinx.jit, "get_options", None) or dolfinx.jit.get_parameters
    return get()["cache_dir"]


def clean_stale_compiles(cache_dir=None, now=None):
    """Remove the files of partial compiles left in the JIT cache by killed runs (their .c older than
    STALE_COMPILE_SECONDS with no .c.cached beside it); a compile of the same form would otherwise wait
    for it and fail.  Returns the module names removed."""
    import os
    import time
    from pathlib import Path
    folder = Path(cache_dir if cache_dir is not None else _jit_cache_dir())
    now = time.time() if now is None else now
    removed = []
    try:
        partial = [c for c in folder.glob("libffcx_*.c") if not c.with_suffix(".c.cached").exists()]
        for c in partial:
            if now - c.stat().st_mtime > STALE_COMPILE_SECONDS:
                for f in folder.glob(c.stem + ".*"):
                    with contextlib.suppress(OSError):
                        os.unlink(f)
                removed.append(c.stem)
    except OSError:                 # an unreadable cache: the JIT itself will say so
        pass
    return removed


_cleaned = []


@quiet_jit()
def form(a, jit_options=None):
    """Compile a UFL form (forms carry their quadrature degree in their measures); no build log.  The
    first call of a process clears stale partial compiles from the JIT cache (clean_stale_compiles), and
    every call waits up to JIT_TIMEOUT for a compile of the same form by another process."""
    if not _cleaned:
        _cleaned.append(clean_stale_compiles())
    kwargs = {_JIT_KEY: {"timeout": JIT_TIMEOUT, "cffi_extra_compile_args": list(JIT_COMPILE_ARGS),
                         **(jit_options or {})}}
    return dolfinx.fem.form(a, **kwargs)


def petsc_vec(f):
    """The PETSc Vec behind a dolfinx Function."""
    x = f.x
    return x.petsc_vec if hasattr(x, "petsc_vec") else f.vector


#: the number of digits of every UFL Constant's count (constant): see _constant_counts_of_one_length
CONSTANT_COUNT_DIGITS = 9


def _constant_counts_of_one_length():
    """Move UFL's global Constant counter to CONSTANT_COUNT_DIGITS digits, once.

    Why: UFL sorts the operands of a sum or product (ufl.sorting.cmp_expr) and orders two Constants by
    their repr, which ends in the Constant's global count — as strings, so "…, 9)" sorts after "…, 10)".
    A model's form then came out in another operand order, hence with another signature, whenever its
    Constants' counts crossed a power of ten differently: the same scene's second model in one process
    (a sweep of resolutions, `--accuracy`, a batch, the tests) compiled its forms again, 60 s for the
    twisted plate's tangent, and filled the JIT cache with copies.  With counts of one length the string
    order is the creation order, the same in every build.  (UFL 2022 keeps the counter in
    Constant._globalcount, UFL 2024 in Constant._counter, an itertools.count.)"""
    import itertools
    start = 10 ** (CONSTANT_COUNT_DIGITS - 1)
    if hasattr(ufl.Constant, "_globalcount"):
        ufl.Constant._globalcount = max(ufl.Constant._globalcount, start)
    else:
        counter = getattr(ufl.Constant, "_counter", None)
        ufl.Constant._counter = itertools.count(max(next(counter) if counter is not None else 0, start))


_constant_counts_of_one_length()


def constant(mesh, value):
    """A dolfinx Constant (scalar or array) of PETSc's scalar type."""
    return dolfinx.fem.Constant(mesh, np.asarray(value, dtype=PETSc.ScalarType))


def create_matrix(a):
    return dolfinx.fem.petsc.create_matrix(a)


def create_vector(L):
    return dolfinx.fem.petsc.create_vector(L)


def assemble_matrix(A, a, bcs, diagonal):
    """Assemble bilinear form a into PETSc matrix A (zeroed first), bc rows set to `diagonal`."""
    A.zeroEntries()
    dolfinx.fem.petsc.assemble_matrix(A, a, bcs=bcs, diagonal=diagonal)
    A.assemble()
    return A


def matrix_assembler(A, a, bcs, diagonal, many=True):
    """A callable that assembles bilinear form `a` into PETSc matrix A (bc rows and columns zero, `diagonal` on
    the bc rows' diagonal) each time it is called, for a form assembled again and again into the same matrix
    (a stiffness that follows the state): a CellAssembler where it takes the form and `many` assemblies are
    to come (its set-up pays back after about five), else dolfinx's assembler."""
    if many and CellAssembler.takes(A, a):
        return CellAssembler(A, a, bcs, diagonal)
    return _DolfinxAssembler(A, a, bcs, diagonal)


class _MatrixAssembly:
    """What matrix_assembler's two kinds share: the matrix A they assemble into."""

    def serves(self, A):
        """Whether this assembly's matrix is A (and not destroyed)."""
        return self.A.handle == A.handle != 0


class _DolfinxAssembler(_MatrixAssembly):
    def __init__(self, A, a, bcs, diagonal):
        self.A, self._args = A, (a, bcs, diagonal)

    def __call__(self):
        return assemble_matrix(self.A, *self._args)


def _coo_functions():
    """(preallocate(A, i, j), set_values(A, v)) of PETSc's COO matrix interface: petsc4py's own methods
    (petsc4py ≥ 3.19, Debian 13) or, on Debian 12's petsc4py 3.18, which lacks them, the same PETSc 3.18
    functions MatSetPreallocationCOO / MatSetValuesCOO through ctypes; None where neither is found."""
    if hasattr(PETSc.Mat, "setPreallocationCOO"):
        return (lambda A, i, j: A.setPreallocationCOO(i, j),
                lambda A, v: A.setValuesCOO(v, addv=PETSc.InsertMode.INSERT_VALUES))
    import ctypes
    try:
        lib = ctypes.CDLL(PETSc.__file__)            # its dependencies hold libpetsc's symbols
        prealloc, set_values = lib.MatSetPreallocationCOO, lib.MatSetValuesCOO
    except (OSError, AttributeError):
        return None
    prealloc.argtypes = [ctypes.c_void_p, ctypes.c_ssize_t, ctypes.c_void_p, ctypes.c_void_p]   # PetscCount
    set_values.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]
    prealloc.restype = set_values.restype = ctypes.c_int

    def checked(name, code):
        if code != 0:
            raise RuntimeError(f"PETSc {name} failed with error code {code}")
    insert = int(PETSc.InsertMode.INSERT_VALUES)
    return (lambda A, i, j: checked("MatSetPreallocationCOO", prealloc(A.handle, i.size, i.ctypes.data, j.ctypes.data)),
            lambda A, v: checked("MatSetValuesCOO", set_values(A.handle, v.ctypes.data, insert)))


_COO = _coo_functions()


#: the most element values (cells × (dofs per cell)²) a CellAssembler keeps: PETSc's COO set-up holds about
#: 4 × 8 bytes per value for a moment, and the values and the map 2 × 8 bytes as long as the matrix lives
#: (the demo's solid, Q2 80×4×1: 2.1 M values; the million-DOF solid: 212 M, which stays with dolfinx's
#: insertion and inside its 16 GB)
COO_MAX_ENTRIES = 20_000_000


class CellAssembler(_MatrixAssembly):
    """Assembly of a bilinear form of cell integrals into one AIJ matrix, again and again, with PETSc's COO
    insertion instead of dolfinx's MatSetValuesLocal.

    The numbers are dolfinx's: the same generated kernel is called on the same cells with the same packed
    coefficients, constants and coordinates.  Only the insertion differs.  When the assembler is made, the
    matrix's pattern is set once from every element's (row, column) pairs: bc rows and columns are dropped
    (index −1) and the owned bc dofs get their diagonal.  Each call runs the kernels into one array of values,
    and PETSc sums the values into place through the stored map.  dolfinx's insertion searches every
    column of every element row in the matrix: for the solid's Q2 tangent on 80×4×1 cells that is 34 of
    its 75 ms; here the kernels take 41–43 ms and the whole assembly 48–51 ms (docs/solvers.md).  The matrix then
    holds no entries in the bc rows and columns except the diagonal (dolfinx keeps explicit zeros there).

    The cost is memory: the element values (cells × (dofs per cell)²) and PETSc's map, about 2 × 8 bytes
    per value, are kept while the matrix lives."""

    @staticmethod
    def takes(A, a):
        """Whether this assembler can take form `a` into A: one cell integral over all cells and nothing
        else, at most COO_MAX_ENTRIES element values, an AIJ matrix, PETSc's COO functions found, the same
        space for rows and columns, an element that needs no dof transformations (Lagrange), real scalars."""
        cpp = getattr(a, "_cpp_object", a)
        V = a.function_spaces[0]
        cell = dolfinx.fem.IntegralType.cell
        if set(cpp.integral_types) != {cell} or list(cpp.integral_ids(cell)) != [-1]:
            return False
        dofs = V.dofmap.index_map_bs * V.dofmap.dof_layout.num_dofs
        mesh = V.mesh                   # the global count: every rank decides alike (the COO set-up is collective)
        if mesh.topology.index_map(mesh.topology.dim).size_global * dofs ** 2 > COO_MAX_ENTRIES:
            return False
        return (_COO is not None and A.getType() in ("seqaij", "mpiaij") and PETSc.ScalarType == np.float64
                and len(a.function_spaces) == 2 and a.function_spaces[1] is V
                and not V.element.needs_dof_transformations)

    def __init__(self, A, a, bcs, diagonal):
        import cffi
        self.A = A
        self._cpp = getattr(a, "_cpp_object", a)
        cell = dolfinx.fem.IntegralType.cell
        self._ffi = cffi.FFI()
        uf = a.ufcx_form
        if hasattr(uf, "form_integrals"):          # 0.9: one flat list, cell integrals (ufcx type 0) first
            integral = uf.form_integrals[uf.form_integral_offsets[0]]
        else:                                      # 0.5: a list per ufcx integral type, cell = 0
            integral = uf.integrals(0)[0]
        self._kernel = integral.tabulate_tensor_float64
        V = a.function_spaces[0]
        mesh = V.mesh
        self._cells = np.asarray(self._cpp.domains(cell, -1), dtype=np.int32)
        geometry = _adjacency_rows(mesh.geometry.dofmap)
        self._coords = np.ascontiguousarray(mesh.geometry.x[geometry[self._cells]])     # (cells, nodes, 3)
        dofmap = V.dofmap
        bs, imap = dofmap.index_map_bs, dofmap.index_map
        blocks = _adjacency_rows(dofmap.list if hasattr(dofmap, "list") else dofmap.map)[self._cells]
        local = (blocks[:, :, None] * bs + np.arange(bs)).reshape(len(self._cells), -1)  # unrolled, cell order
        n_local = bs * (imap.size_local + imap.num_ghosts)
        to_global = (imap.local_to_global(np.arange(imap.size_local + imap.num_ghosts, dtype=np.int32))[:, None] * bs
                     + np.arange(bs)).ravel()
        constrained = np.zeros(n_local, dtype=bool)
        owned_bc = []
        for bc in bcs:
            dofs, n_owned = bc.dof_indices()
            constrained[dofs] = True
            owned_bc.append(dofs[:n_owned])
        owned_bc = np.unique(np.concatenate(owned_bc)) if owned_bc else np.zeros(0, dtype=np.int32)
        index = np.where(constrained[local], -1, to_global[local]).astype(PETSc.IntType)
        n = index.shape[1]
        self._element_size = n * n
        rows = np.concatenate([np.repeat(index, n, axis=1).ravel(), to_global[owned_bc].astype(PETSc.IntType)])
        cols = np.concatenate([np.tile(index, (1, n)).ravel(), to_global[owned_bc].astype(PETSc.IntType)])
        self.values = np.zeros(rows.size)
        self.values[len(self._cells) * self._element_size:] = diagonal
        _COO[0](A, rows, cols)

    def __call__(self):
        cell = (dolfinx.fem.IntegralType.cell, -1)
        coefficients = np.ascontiguousarray(dolfinx.cpp.fem.pack_coefficients(self._cpp)[cell], dtype=np.float64)
        constants = np.ascontiguousarray(dolfinx.cpp.fem.pack_constants(self._cpp), dtype=np.float64)
        n_cells, size = len(self._cells), self._element_size
        element = self.values[:n_cells * size]
        element[:] = 0.0                           # the kernels add into their tensor
        ffi, kernel = self._ffi, self._kernel
        A_p = ffi.cast("double *", element.ctypes.data)
        w_p = ffi.cast("double *", coefficients.ctypes.data)
        c_p = ffi.cast("double *", constants.ctypes.data)
        x_p = ffi.cast("double *", self._coords.ctypes.data)
        nw, nx = coefficients.shape[1] if coefficients.ndim == 2 else 0, self._coords[0].size
        for k in range(n_cells):
            kernel(A_p + k * size, w_p + k * nw, c_p, x_p + k * nx, ffi.NULL, ffi.NULL)
        _COO[1](self.A, self.values)
        self.A.assemble()
        return self.A


def _adjacency_rows(adjacency):
    """A dofmap (0.9: a 2D array, from the C++ dofmap's method map; 0.5: an AdjacencyList of equal-length
    links, from its method list) as a 2D array."""
    if callable(adjacency):
        adjacency = adjacency()
    if isinstance(adjacency, np.ndarray):
        return adjacency
    return adjacency.array.reshape(adjacency.num_nodes, -1)


def assemble_residual(b, L, bcs):
    """b = L(u) with zero on the Dirichlet rows.

    rotblade's Dirichlet data are homogeneous and the iterate is zero on them, so
    the Newton correction there is zero and no lifting (a second pass over the
    boundary cells with the tangent form) is needed.
    """
    with b.localForm() as loc:
        loc.set(0.0)
    dolfinx.fem.petsc.assemble_vector(b, L)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    dolfinx.fem.petsc.set_bc(b, bcs)
    return b


def assemble_scalar(M):
    """This rank's contribution to a compiled scalar form (sum over ranks is the caller's)."""
    return dolfinx.fem.assemble_scalar(M)


#: dolfinx 0.9's Expression.eval takes the mesh and the entities, 0.5's the cells only
_EVAL_TAKES_MESH = "mesh" in inspect.signature(dolfinx.fem.Expression.eval).parameters


@quiet_jit()
def expression(e, points):
    """A UFL expression compiled for evaluation at the reference-cell points `points` (n, tdim)."""
    return dolfinx.fem.Expression(e, np.asarray(points, dtype=np.float64))


def evaluate(expr, mesh, cells):
    """(len(cells), points, value size) values of a compiled `expression` on the given local cells."""
    cells = np.asarray(cells, dtype=np.int32)
    values = expr.eval(mesh, cells) if _EVAL_TAKES_MESH else expr.eval(cells)
    return np.asarray(values).reshape(cells.size, expr.X().shape[0], -1)


def owned_cells(mesh):
    """Local indices of the cells this rank owns (ghosts excluded)."""
    return np.arange(mesh.topology.index_map(mesh.topology.dim).size_local, dtype=np.int32)


def locate_boundary_dofs(V, marker):
    """Dofs of V on boundary facets where marker(x) is true (x has shape (3, n))."""
    mesh = V.mesh
    fdim = mesh.topology.dim - 1
    facets = dolfinx.mesh.locate_entities_boundary(mesh, fdim, marker)
    return dolfinx.fem.locate_dofs_topological(V, fdim, facets)


def boundary_measure(mesh, marker, metadata=None):
    """ds restricted to the boundary facets where marker(x) is true (x has shape (3, n))."""
    fdim = mesh.topology.dim - 1
    mesh.topology.create_connectivity(fdim, mesh.topology.dim)
    facets = np.sort(dolfinx.mesh.locate_entities_boundary(mesh, fdim, marker)).astype(np.int32)
    tags = dolfinx.mesh.meshtags(mesh, fdim, facets, np.ones(len(facets), dtype=np.int32))
    return ufl.Measure("ds", domain=mesh, subdomain_data=tags, metadata=metadata or {})(1)


def zero_dirichlet(V, dofs):
    """Homogeneous Dirichlet condition u = 0 on `dofs` (all components of a blocked space)."""
    zero = np.zeros(V.dofmap.index_map_bs, dtype=PETSc.ScalarType)
    return dolfinx.fem.dirichletbc(zero, dofs, V)


def function(V, name=None):
    f = dolfinx.fem.Function(V)
    if name:
        f.name = name
    return f


def scatter_forward(f):
    f.x.scatter_forward()


def owned_dof_coordinates(V):
    """Coordinates (n_owned_nodes, 3) of the dof nodes this rank owns."""
    n = V.dofmap.index_map.size_local
    return V.tabulate_dof_coordinates()[:n]


def global_size(V):
    im = V.dofmap.index_map
    return im.size_global * V.dofmap.index_map_bs


class ModeFields:
    """Mode shapes of a vector field on disk, readable by ParaView: XDMF (+HDF5) on every release,
    interpolated to vector P1 (dolfinx 0.9's XDMF only writes fields of the mesh's degree);
    and VTX (ADIOS2, the field's own degree) where dolfinx has it (0.9 on Debian 13, not 0.5.2).
    `write(t, {name: owned array})` writes one time step (t: the rotor speed)."""

    @quiet_jit()
    def __init__(self, comm, V, stem, names):
        import dolfinx.io
        mesh = V.mesh
        self.names = list(names)
        self.fields = {n: function(V, n) for n in self.names}
        V1 = vector_space(mesh, 1, dim=V.dofmap.index_map_bs)
        self.p1 = {n: function(V1, n) for n in self.names}
        self.paths = [str(stem) + ".xdmf"]
        self.xdmf = dolfinx.io.XDMFFile(comm, self.paths[0], "w")
        self.xdmf.write_mesh(mesh)
        self.vtx = None
        if hasattr(dolfinx.io, "VTXWriter"):
            self.paths.append(str(stem) + ".bp")
            self.vtx = dolfinx.io.VTXWriter(comm, self.paths[1], list(self.fields.values()), engine="BP4")

    @quiet_jit()
    def write(self, t, arrays):
        for name, values in arrays.items():
            f = self.fields[name]
            n = len(values)
            f.x.array[:n] = values
            f.x.scatter_forward()
            self.p1[name].interpolate(f)
            self.xdmf.write_function(self.p1[name], float(t))
        if self.vtx is not None:
            self.vtx.write(float(t))

    def close(self):
        self.xdmf.close()
        if self.vtx is not None:
            self.vtx.close()


def rigid_body_nullspace(V, A):
    """The six rigid-body motions of a 3-component displacement space V (translations, rotations about
    the centroid of the dof nodes) as an orthonormal PETSc NullSpace in A's layout: the near-nullspace an
    algebraic multigrid preconditioner (GAMG, BoomerAMG) of an elastic stiffness needs.  A dolfinx matrix
    holds V's owned dofs in V's blocked order on every release, so the vectors are filled from the owned
    dof coordinates (collective)."""
    from mpi4py import MPI
    x = owned_dof_coordinates(V)
    comm = V.mesh.comm
    n = comm.allreduce(x.shape[0], op=MPI.SUM)
    c = comm.allreduce(x.sum(axis=0), op=MPI.SUM) / n
    r = x - c
    basis = []
    for k in range(6):
        v = A.createVecRight()
        a = np.zeros((x.shape[0], 3))
        if k < 3:
            a[:, k] = 1.0
        else:
            e = np.eye(3)[k - 3]
            a[:] = np.cross(e, r)
        v.setArray(a.reshape(-1))
        for b in basis:                      # modified Gram–Schmidt: PETSc wants an orthonormal basis
            v.axpy(-v.dot(b), b)
        v.scale(1.0 / v.norm())
        basis.append(v)
    return PETSc.NullSpace().create(vectors=basis, comm=comm)
