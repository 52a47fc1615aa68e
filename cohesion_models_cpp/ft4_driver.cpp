/* liggghts-ft4: runs a LIGGGHTS deck like `liggghts -in deck`, with the
   ft4cal cohesion models available. The plugin libft4cohesion.so is a
   link-time dependency (forced with --no-as-needed), so its registration
   objects run before main(). */
#include <mpi.h>
#include "lammps.h"
#include "input.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    lmp->input->file();
    delete lmp;
    MPI_Finalize();
    return 0;
}
