# StabDB as an operator runs it: docker/entrypoint.sh migrates, seeds once, makes the first admin key
# (STABDB_BOOTSTRAP_ADMIN_KEY_FILE, or printed once to the log) and execs the server as PID 1, so `docker stop`
# stops it gracefully. Runs as an unprivileged user; every Python package pinned by constraints.txt.
# BASE: any Debian-family image with python3 >= 3.11 and its venv module. The default comes from a registry;
# without one, docker/base.sh makes a Debian bookworm base from Debian's own packages (README, "Running in a
# container"). The packages go into a virtual environment, so the base's own Python is never changed.
ARG BASE=python:3.11-slim
FROM ${BASE}
ENV VIRTUAL_ENV=/opt/stabdb \
    PATH=/opt/stabdb/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    PYTHONUNBUFFERED=1
WORKDIR /srv/stabdb
COPY pyproject.toml README.md alembic.ini constraints.txt ./
COPY app app
COPY migrations migrations
COPY seed_data seed_data
COPY frontend frontend
COPY docs docs
COPY docker docker
RUN python3 -m venv /opt/stabdb \
 && pip install --no-cache-dir --disable-pip-version-check -c constraints.txt -e . \
 && useradd --system --uid 10001 --home-dir /srv/stabdb --shell /usr/sbin/nologin stabdb \
 && mkdir -p /data && chown stabdb /data
# one BLAS thread per process: the workers and their analysis processes are the parallelism (one per core), and
# OpenBLAS's own threads contending with them make the estimate's small lattice solves 10-100 times slower
# (docs/benchmarks.md, The estimate from geometry)
ENV STABDB_DATABASE_URL=sqlite:////data/stabdb.sqlite3 \
    STABDB_WRITE_AUTH=required \
    OPENBLAS_NUM_THREADS=1
USER stabdb
VOLUME /data
EXPOSE 8000
# the port the entrypoint serves on (STABDB_PORT, 8000 unless set); GET /healthz answers before anything else
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
  CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:%s/healthz' % os.environ.get('STABDB_PORT', '8000'), timeout=4)"]
ENTRYPOINT ["/srv/stabdb/docker/entrypoint.sh"]
