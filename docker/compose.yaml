# ALA with Docker Compose (or podman-compose):
#
#   export ALA_TOKEN=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
#   docker compose -f docker/compose.yaml up -d --build     (or, in docker/: docker compose up -d)
#
# then open http://127.0.0.1:8080/ and give the token when the dashboard asks for it.
# Inside the container alad listens on all interfaces, so it needs the token: it refuses to
# start without one. The port is published on the host's loopback only; to offer it to other
# machines, put a TLS proxy in front, or change the `ports` line (the token still guards /api/).
name: ala

services:
  alad:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: ala:latest
    environment:
      ALA_TOKEN: ${ALA_TOKEN:?set ALA_TOKEN to the API token (visible ASCII, no spaces)}
      # ALA_THREADS: "4"     # runs computed at once; default one per core (ALA_WORKERS works too)
    ports:
      - "127.0.0.1:${ALA_HOST_PORT:-8080}:8080"
    volumes:
      - ala-data:/data
    restart: unless-stopped
    # SIGTERM checkpoints the running runs and exits within 10 s; leave a margin before SIGKILL.
    stop_signal: SIGTERM
    stop_grace_period: 20s

volumes:
  ala-data:
