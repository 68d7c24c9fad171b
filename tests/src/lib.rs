//! Integration tests for the cloth2tex binary live in `tests/` beside this file.
