# The integration-suite image (compose profile "integration"): the whole workspace with the dev
# tools, Chromium for the docs test, run against the stack's Postgres and Redis.
FROM python:3.11-slim-bookworm
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium \
    && rm -rf /var/lib/apt/lists/*
ENV PYTHONUNBUFFERED=1 UV_LINK_MODE=copy UV_PROJECT_ENVIRONMENT=/opt/venv PATH=/opt/venv/bin:$PATH
RUN pip install --no-cache-dir "uv==0.13.14"
WORKDIR /app
COPY . .
RUN uv sync --frozen --all-packages
CMD ["pytest", "-m", "integration", "tests/integration", "tests/motionstore"]
