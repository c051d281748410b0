//! Kalman filtering with time-correlated plus white measurement noise (see issue 5).
