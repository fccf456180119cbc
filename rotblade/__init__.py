"""rotblade: natural frequencies of rotating blades."""
import os as _os
import sys as _sys

__version__ = "0.1.0"

#: Variables a parallel launcher sets in each process it starts (Open MPI's mpirun 4 and 5, PMIx,
#: MPICH's hydra, Slurm's srun): a process with none of them is an MPI singleton.
LAUNCHER_VARIABLES = ("OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_PROCID")


def singleton_transport(environ):
    """The MCA settings a singleton run (`rotblade ...` without mpirun) starts Open MPI with.

    A singleton talks to no other process, yet Open MPI 4.1's MPI_Init probes its network
    point-to-point layers first: 0.33 s of wall time on this machine (0.05 s of CPU), against
    0.11 s with the ob1 layer named (docs/solvers.md, "Start-up").  ob1 is Open MPI's own layer
    over shared memory and TCP, so nothing a singleton does changes.  Under a launcher, or where
    the user names a layer, nothing is set: a cluster's choice (UCX, libfabric) stays its own."""
    if any(k in environ for k in LAUNCHER_VARIABLES) or "OMPI_MCA_pml" in environ:
        return {}
    return {"OMPI_MCA_pml": "ob1"}


#: what this process set of singleton_transport's settings (none where MPI had already started)
SINGLETON_SETTINGS = singleton_transport(_os.environ) if "mpi4py.MPI" not in _sys.modules else {}
_os.environ.update(SINGLETON_SETTINGS)


def child_environment(environ=None, settings=None):
    """`environ` (os.environ) without the `settings` (SINGLETON_SETTINGS) this process made for itself as a
    singleton: a process it starts — mpirun above all, whose ranks are no singletons — chooses its own
    transport, as from a shell."""
    environ = dict(_os.environ if environ is None else environ)
    for key, value in (SINGLETON_SETTINGS if settings is None else settings).items():
        if environ.get(key) == value:
            del environ[key]
    return environ
