"""``rig=``, the query parameter of every motion output, as one FastAPI dependency.

A route takes ``rig: TargetRigDep`` and passes its motions through ``on_rig(motions, rig)``
(`motionapi.rigs.reading.on_rig`) before encoding them; that is all an output needs.
"""

from __future__ import annotations

from functools import partial
from typing import Annotated

from fastapi import Depends, Query
from fastapi.concurrency import run_in_threadpool

from motionapi.deps import RuntimeDep, TenantDep
from motionapi.rigs import service
from motionapi.rigs.reading import TargetRig, on_rig
from motionapi.runtime import Runtime
from motionstore.tenants.tables import Tenant

RIG_DESCRIPTION = (
    "perform the motion on this rig: `builtin:<name>` (GET /v1/rigs lists them) or an uploaded "
    "rig's id; the joints are matched by name and body part, feet that were planted stay planted"
)


async def target_rig(
    runtime: RuntimeDep,
    tenant: TenantDep,
    rig: Annotated[str | None, Query(max_length=100, description=RIG_DESCRIPTION)] = None,
) -> TargetRig | None:
    """The rig ``?rig=`` names (404 if unknown), or None without one. Async, so that the many
    requests without a rig do not pay a thread hand-off; reading one runs in the thread pool,
    in a session of its own (taking the route's session and blob store as dependencies cost
    every output request their dependency nodes, rig or not)."""
    if rig is None:
        return None
    return await run_in_threadpool(partial(_read_target, runtime, tenant, rig))


def _read_target(runtime: Runtime, tenant: Tenant, rig_id: str) -> TargetRig:
    with runtime.sessions() as session:
        return service.target_rig(
            session=session,
            blobs=runtime.blobs,
            tenant=tenant,
            cache=runtime.rigs,
            data_dir=runtime.settings.data_dir,
            rig_id=rig_id,
        )


TargetRigDep = Annotated[TargetRig | None, Depends(target_rig)]

__all__ = ["TargetRigDep", "on_rig", "target_rig"]
