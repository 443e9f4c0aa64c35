# Lint rules for docs/openapi.yaml: Redocly's recommended set, every warning an error (CI fails on
# any), with the few exceptions below, each for a reason.
extends:
  - recommended-strict
rules:
  # The daemon is on loopback by default: http://127.0.0.1:8080 is the truth, not a mistake.
  no-server-example.com: error
  # /{file} (the dashboard's files) and /api/v1/... cannot clash in the daemon: it routes /api/
  # first. Redocly sees /{file} and /livez as ambiguous.
  no-ambiguous-paths: off
