"""perf/validate: run every SPEC 9 experiment and write docs/validation.md (issue 8)."""
