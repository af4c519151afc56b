# The API image (also runs the one-shot `migrate` service). Build from the repository root:
#   docker build -f services/api/Dockerfile .
FROM python:3.11-slim-bookworm
# Blender headless writes the FBX outputs (motionmodel.io.fbx); its glTF importer needs Debian's numpy.
RUN apt-get update && apt-get install -y --no-install-recommends blender python3-numpy && rm -rf /var/lib/apt/lists/*
ENV PYTHONUNBUFFERED=1 UV_LINK_MODE=copy UV_PROJECT_ENVIRONMENT=/opt/venv PATH=/opt/venv/bin:$PATH
RUN pip install --no-cache-dir "uv==0.13.14"
WORKDIR /app
COPY pyproject.toml uv.lock alembic.ini ./
COPY libs libs
COPY services services
COPY migrations migrations
RUN uv sync --frozen --no-dev --package motionapi
# The numba kernels compile into a cache the unprivileged user can read and extend.
ENV NUMBA_CACHE_DIR=/var/cache/numba
RUN python -c "from motionmodel.core import kernels; from motionmodel.analysis import contact_kernels; from motionmodel.io import decimal_text; kernels.warm_up(); contact_kernels.warm_up(); decimal_text.warm_up()" && chmod -R a+rwX /var/cache/numba
ENV MOTIONMODEL_HOST=0.0.0.0 MOTIONMODEL_PORT=8000 MOTIONMODEL_ALEMBIC_INI=/app/alembic.ini
EXPOSE 8000
USER nobody
CMD ["python", "-m", "motionapi"]
