FROM python:3.11-slim
WORKDIR /srv/stabdb
COPY pyproject.toml README.md alembic.ini ./
COPY app app
COPY migrations migrations
COPY seed_data seed_data
COPY frontend frontend
RUN pip install --no-cache-dir -e .
ENV STABDB_DATABASE_URL=sqlite:////data/stabdb.sqlite3
VOLUME /data
EXPOSE 8000
CMD ["sh", "-c", "stabdb db upgrade && stabdb seed && stabdb serve --host 0.0.0.0 --port 8000"]
