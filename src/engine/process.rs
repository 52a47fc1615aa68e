//! Spawning LIGGGHTS: unbuffered output, time-out, captured logs.
