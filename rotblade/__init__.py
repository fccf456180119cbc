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


if "mpi4py.MPI" not in _sys.modules:       # MPI not started yet: the settings still apply
    _os.environ.update(singleton_transport(_os.environ))
