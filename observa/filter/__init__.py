"""The independent simulator, the EKF, and ``verify``, which checks the views
against a filter run on simulated data."""
