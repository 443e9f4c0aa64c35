# An override of compose.postgres.yaml for machines without an image registry: PostgreSQL 15
# built from Debian's packages (docker/postgres/Dockerfile) instead of the official image.
#
#   docker compose -f docker/compose.postgres.yaml -f docker/compose.postgres.local.yaml up -d --build
#
# scripts/test-container runs the pair with podman-compose.
services:
  postgres:
    build:
      context: ..
      dockerfile: docker/postgres/Dockerfile
    image: ala-postgres:15
