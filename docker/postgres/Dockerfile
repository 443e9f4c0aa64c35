# PostgreSQL 15 from Debian's own packages, for compose.postgres.yaml where the official
# postgres image cannot be pulled (no registry: scripts/test-container builds this one from the
# same local debian:bookworm base as the ALA image) or is not wanted:
#
#   docker build -f docker/postgres/Dockerfile -t ala-postgres:15 .   (from the repository root)
#   docker compose -f docker/compose.postgres.yaml -f docker/compose.postgres.local.yaml up -d
#
# It honours the official image's settings that compose.postgres.yaml uses (POSTGRES_USER,
# POSTGRES_PASSWORD, POSTGRES_DB, the data in /var/lib/postgresql/data, pg_isready for the
# health check): the first start makes the cluster (password authentication over TCP), later
# starts use it. The server runs as the user postgres; PID 1 is the server itself, so SIGTERM
# is its "smart" shutdown and SIGINT its fast one.
FROM debian:bookworm-slim
ARG DEBIAN_FRONTEND=noninteractive
# Debian's package would make a cluster of its own under /var/lib/postgresql/15/main: not wanted.
RUN mkdir -p /etc/postgresql-common \
 && echo 'create_main_cluster = false' >/etc/postgresql-common/createcluster.conf \
 && apt-get update \
 && apt-get install -y --no-install-recommends postgresql-15 \
 && rm -rf /var/lib/apt/lists/*
COPY docker/postgres/entrypoint.sh /usr/local/bin/ala-postgres-entrypoint
ENV PATH=/usr/lib/postgresql/15/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    PGDATA=/var/lib/postgresql/data
VOLUME /var/lib/postgresql/data
EXPOSE 5432
STOPSIGNAL SIGINT
ENTRYPOINT ["/usr/local/bin/ala-postgres-entrypoint"]
