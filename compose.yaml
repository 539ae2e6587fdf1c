# StabDB on PostgreSQL: `docker compose up`. The first admin key is the secret in ./secrets/admin_key
# (create it first: printf 'sdb_%s' "$(openssl rand -base64 32 | tr '+/' '-_' | tr -d '=')" > secrets/admin_key).
services:
  db:
    image: postgres:16
    environment:
      POSTGRES_USER: stabdb
      POSTGRES_PASSWORD: stabdb
      POSTGRES_DB: stabdb
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U stabdb -d stabdb"]
      interval: 5s
      timeout: 5s
      retries: 10
  stabdb:
    build:
      context: .
      args:  # STABDB_BASE=$(sh docker/base.sh) where no registry is reachable (README, "Running in a container")
        BASE: ${STABDB_BASE:-python:3.11-slim}
    depends_on:
      db:
        condition: service_healthy
    environment:
      STABDB_DATABASE_URL: postgresql+psycopg://stabdb:stabdb@db:5432/stabdb
      STABDB_BOOTSTRAP_ADMIN_KEY_FILE: /run/secrets/admin_key
    secrets:
      - admin_key
    ports:
      - "8000:8000"
    stop_grace_period: 10s
secrets:
  admin_key:
    file: ./secrets/admin_key
volumes:
  pgdata:
