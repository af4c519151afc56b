# The whole stack: docker compose up  (workers scale: docker compose up --scale worker=4)
# Integration suite against it: docker compose --profile integration run --rm integration
# Settings are MOTIONMODEL_* environment variables (services/api/src/motionapi/settings.py,
# services/worker/src/motionworker/settings.py); blobs live in Postgres so workers on other
# hosts need nothing but the database and the broker.
name: motionmodel

x-motionmodel-env: &motionmodel-env
  MOTIONMODEL_DATABASE_URL: postgresql+psycopg://motionmodel:motionmodel@postgres:5432/motionmodel
  MOTIONMODEL_BROKER_URL: redis://redis:6379/0
  MOTIONMODEL_BLOB_STORE: database
  MOTIONMODEL_JOB_STALE_AFTER_S: "300"

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: motionmodel
      POSTGRES_PASSWORD: motionmodel
      POSTGRES_DB: motionmodel
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U motionmodel -d motionmodel"]
      interval: 5s
      timeout: 3s
      retries: 20

  redis:
    image: redis:7
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redisdata:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 20

  migrate:
    build:
      context: .
      dockerfile: services/api/Dockerfile
    command: ["python", "-m", "motionapi.admin", "migrate"]
    environment:
      <<: *motionmodel-env
    depends_on:
      postgres:
        condition: service_healthy
    restart: "no"

  api:
    build:
      context: .
      dockerfile: services/api/Dockerfile
    command: ["python", "-m", "motionapi"]
    environment:
      <<: *motionmodel-env
      MOTIONMODEL_HOST: 0.0.0.0
      MOTIONMODEL_PORT: "8000"
      MOTIONMODEL_BOOTSTRAP_API_KEY: ${MOTIONMODEL_BOOTSTRAP_API_KEY:-}
      MOTIONMODEL_MAX_UPLOAD_BYTES: "33554432"
    ports:
      - "8000:8000"
    depends_on:
      migrate:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=3)"]
      interval: 10s
      timeout: 5s
      retries: 10

  worker:
    build:
      context: .
      dockerfile: services/worker/Dockerfile
    command: ["celery", "-A", "motionworker.app", "worker", "--concurrency", "1", "--loglevel", "info"]
    environment:
      <<: *motionmodel-env
    depends_on:
      migrate:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD-SHELL", "celery -A motionworker.app inspect ping -d celery@$$HOSTNAME --timeout 5"]
      interval: 30s
      timeout: 15s
      retries: 5
    stop_grace_period: 60s

  integration:
    profiles: ["integration"]
    build:
      context: .
      dockerfile: tests/integration/Dockerfile
    command: ["pytest", "-m", "integration", "tests/integration", "tests/motionstore"]
    environment:
      CI: "true"
      MOTIONMODEL_TEST_POSTGRES_URL: postgresql+psycopg://motionmodel:motionmodel@postgres:5432/motionmodel
      MOTIONMODEL_TEST_REDIS_URL: redis://redis:6379/13
      MOTIONMODEL_DATA_DIR: /data
    volumes:
      - ../shared/data:/data:ro
    depends_on:
      postgres:
        condition: service_healthy
      redis:
        condition: service_healthy

volumes:
  pgdata:
  redisdata:
