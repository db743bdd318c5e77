//! The ctask plan document (`ctask-plan/1`).
