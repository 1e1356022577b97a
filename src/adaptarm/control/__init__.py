"""Controller pieces, each a pure function: the computed-torque law and the estimator."""
