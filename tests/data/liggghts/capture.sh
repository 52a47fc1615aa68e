#!/bin/sh
# Re-capture the LIGGGHTS output the parser tests read (LIGGGHTS 3.8, 1 rank).
# Run from this directory: sh capture.sh
set -u
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() { stdbuf -o0 -e0 liggghts -in "$1.in" -log "$1.log" > "$1.screen" 2>&1; }
run settle                                   # two runs, fix print, dump custom
run error                                    # unknown fix style after one run
run error_file                               # ERROR on proc 0: missing mesh file
run blowup                                   # lost atoms, nan/inf in thermo and print
run prenone                                  # run … pre no post no, thermo without Step
run plate                                    # force-controlled rotating plate (~20 s)
mpirun --oversubscribe -np 2 stdbuf -o0 -e0 liggghts -in ranks2.in -log ranks2.log > ranks2.screen 2>&1
timeout 3 stdbuf -o0 -e0 liggghts -in sigterm.in -log sigterm.log > sigterm.screen 2>&1
timeout -s KILL 3 stdbuf -o0 -e0 liggghts -in killed.in -log killed.log > killed.screen 2>&1
rm -f restart_forced_liggghts_*.data         # written by LIGGGHTS on SIGTERM
