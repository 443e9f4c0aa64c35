# ALA on PostgreSQL: one database and two alad nodes sharing it (docs/scaling.md).
#
#   export ALA_TOKEN=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
#   export ALA_DB_PASSWORD=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
#   docker compose -f docker/compose.postgres.yaml up -d --build
#
# Both nodes serve the whole API and dashboard (node 1 on 127.0.0.1:8080, node 2 on :8081): a job
# submitted to one is worked on by whichever node claims its runs first, and its events stream
# live from either. Stop a node (or kill it) and the other takes its runs over once their leases
# expire (ALA_LEASE_MS, 30 s by default), resuming from the last checkpoint. More nodes: copy a
# node's service with another host port. The database lives in the ala-pg volume; nothing is
# kept in the nodes. Without an image registry, add `-f docker/compose.postgres.local.yaml`
# (PostgreSQL built from Debian's packages); scripts/test-container runs that pair.
name: ala-postgres

x-alad: &alad
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: ala:latest
  environment:
    ALA_TOKEN: ${ALA_TOKEN:?set ALA_TOKEN to the API token (visible ASCII, no spaces)}
    ALA_DB: postgresql://ala:${ALA_DB_PASSWORD:?set ALA_DB_PASSWORD}@postgres:5432/ala
    # ALA_WORKERS: "4"       # runs computed at once per node; default one per core
    # ALA_LEASE_MS: "30000"  # how long a silent node keeps its runs
  depends_on:
    postgres:
      condition: service_healthy
  restart: unless-stopped
  # SIGTERM checkpoints the running runs, gives them back to the queue and exits within 10 s.
  stop_signal: SIGTERM
  stop_grace_period: 20s

services:
  postgres:
    image: docker.io/library/postgres:15-bookworm
    environment:
      POSTGRES_USER: ala
      POSTGRES_PASSWORD: ${ALA_DB_PASSWORD:?set ALA_DB_PASSWORD}
      POSTGRES_DB: ala
    volumes:
      - ala-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U ala -d ala"]
      interval: 5s
      timeout: 5s
      retries: 12
    restart: unless-stopped

  alad-1:
    <<: *alad
    ports:
      - "127.0.0.1:${ALA_HOST_PORT_1:-8080}:8080"

  alad-2:
    <<: *alad
    ports:
      - "127.0.0.1:${ALA_HOST_PORT_2:-8081}:8080"

volumes:
  ala-pg:
