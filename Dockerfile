# StabDB as an operator runs it: docker/entrypoint.sh migrates, seeds once, makes the first admin key
# (STABDB_BOOTSTRAP_ADMIN_KEY_FILE, or printed once to the log) and execs the server as PID 1, so `docker stop`
# stops it gracefully. Runs as an unprivileged user; every Python package pinned by constraints.txt.
FROM python:3.11-slim
WORKDIR /srv/stabdb
COPY pyproject.toml README.md alembic.ini constraints.txt ./
COPY app app
COPY migrations migrations
COPY seed_data seed_data
COPY frontend frontend
COPY docs docs
COPY docker docker
RUN pip install --no-cache-dir -c constraints.txt -e . \
 && useradd --system --uid 10001 --home-dir /srv/stabdb --shell /usr/sbin/nologin stabdb \
 && mkdir -p /data && chown stabdb /data
ENV STABDB_DATABASE_URL=sqlite:////data/stabdb.sqlite3 \
    STABDB_WRITE_AUTH=required
USER stabdb
VOLUME /data
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
  CMD ["python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4)"]
ENTRYPOINT ["/srv/stabdb/docker/entrypoint.sh"]
