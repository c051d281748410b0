//! `gpsnoise kf`, `gpsnoise paper-sim` and `gpsnoise filter` (issue 5).
