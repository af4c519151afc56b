"""``python -m motionapi.admin``: create tenants and API keys, run migrations.

python -m motionapi.admin migrate
python -m motionapi.admin create-tenant acme
python -m motionapi.admin create-key acme --name ci     # prints the key once
python -m motionapi.admin webhook-secret acme [--rotate] # the key that signs acme's callbacks
"""

from __future__ import annotations

import argparse
import sys

from motionapi.migrate import upgrade_head
from motionapi.settings import load_settings
from motionapi.tenants import service as tenants
from motionstore.db import make_engine, make_sessionmaker
from motionstore.errors import DomainError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m motionapi.admin", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("migrate", help="upgrade the database to the latest schema")
    tenant = sub.add_parser("create-tenant", help="create a tenant")
    tenant.add_argument("name")
    key = sub.add_parser("create-key", help="create an API key for a tenant (created if missing); prints it")
    key.add_argument("tenant")
    key.add_argument("--name", default="", help="a note for the key, e.g. who holds it")
    secret = sub.add_parser("webhook-secret", help="print a tenant's callback signing secret")
    secret.add_argument("tenant")
    secret.add_argument("--rotate", action="store_true", help="replace it with a new one first")
    args = parser.parse_args(argv)

    settings = load_settings()
    if args.command == "migrate":
        upgrade_head(settings.database_url)
        return 0
    engine = make_engine(settings.database_url, **settings.engine_options())
    try:
        with make_sessionmaker(engine)() as session:
            if args.command == "create-tenant":
                created = tenants.create_tenant(session=session, name=args.name)
                print(created.id)
            elif args.command == "webhook-secret":
                print(tenants.webhook_secret(session=session, tenant_name=args.tenant, rotate=args.rotate))
            else:
                print(tenants.create_key(session=session, tenant_name=args.tenant, key_name=args.name))
    except DomainError as exc:
        print(f"error: {exc.detail}", file=sys.stderr)
        return 1
    finally:
        engine.dispose()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
