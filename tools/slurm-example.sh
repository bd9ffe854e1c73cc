#!/bin/bash
# A SLURM job of one long vanedem run that survives its time limit (docs/robustness.md, "SLURM"):
#
#   sbatch tools/slurm-example.sh            (EXPERIMENT, OUTPUT, VANEDEM in the environment)
#
# `--signal=B:USR1@60` has SLURM send SIGUSR1 60 s before the time limit, and `B:` sends it to
# this batch shell only (without `B:` it goes to the job steps started by srun, and not to the
# shell). The shell passes it on to the engine, which saves a checkpoint beside its output,
# OUT.h5.checkpoint, and exits with 138 (128 + SIGUSR1); the job then puts itself back in the
# queue, and its next start continues the run (--resume-if-possible) where it stopped. The
# finished OUT.h5 is bit-identical to an uninterrupted run on the same thread count.
#
#SBATCH --job-name=vanedem
#SBATCH --time=24:00:00
#SBATCH --cpus-per-task=2
#SBATCH --signal=B:USR1@60
#SBATCH --requeue
#SBATCH --open-mode=append

VANEDEM=${VANEDEM:-build/bin/vanedem}
EXPERIMENT=${EXPERIMENT:-experiments/paper.toml}
OUTPUT=${OUTPUT:-build/runs/long/run.h5}
THREADS=${SLURM_CPUS_PER_TASK:-1}

# The engine in the background, so that this shell can pass the signal on (a shell waiting for a
# foreground command runs its traps only once the command has ended).
"$VANEDEM" run "$EXPERIMENT" -o "$OUTPUT" --quiet --resume-if-possible --threads "$THREADS" &
engine=$!
trap 'kill -USR1 "$engine"' USR1
wait "$engine"
status=$?
if [ "$status" -gt 128 ] && kill -0 "$engine" 2>/dev/null; then
  wait "$engine"  # the wait was cut short by the signal: wait for the checkpoint and the exit
  status=$?
fi
if [ "$status" -eq 138 ] && [ -n "${SLURM_JOB_ID:-}" ]; then
  scontrol requeue "$SLURM_JOB_ID"  # the next start resumes from the checkpoint
fi
exit "$status"
