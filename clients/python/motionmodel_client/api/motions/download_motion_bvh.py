from http import HTTPStatus
from io import BytesIO
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    motion_id: UUID,
    *,
    rotation_order: None | str | Unset = UNSET,
    fps: float | None | Unset = UNSET,
    rig: None | str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_rotation_order: None | str | Unset
    if isinstance(rotation_order, Unset):
        json_rotation_order = UNSET
    else:
        json_rotation_order = rotation_order
    params["rotation_order"] = json_rotation_order

    json_fps: float | None | Unset
    if isinstance(fps, Unset):
        json_fps = UNSET
    else:
        json_fps = fps
    params["fps"] = json_fps

    json_rig: None | str | Unset
    if isinstance(rig, Unset):
        json_rig = UNSET
    else:
        json_rig = rig
    params["rig"] = json_rig

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/motions/{motion_id}/bvh".format(
            motion_id=quote(str(motion_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> File | Problem | None:
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[File | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    rotation_order: None | str | Unset = UNSET,
    fps: float | None | Unset = UNSET,
    rig: None | str | Unset = UNSET,
) -> Response[File | Problem]:
    """Download a motion as BVH

     The clip as BVH: the uploaded bytes as they were (ASF/AMC uploads as converted BVH), or
    rewritten in another rotation order and/or frame rate, or performed by another `rig`.

    Args:
        motion_id (UUID):
        rotation_order (None | str | Unset): rewrite every joint in this Euler order
        fps (float | None | Unset): resample to this frame rate
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        motion_id=motion_id,
        rotation_order=rotation_order,
        fps=fps,
        rig=rig,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    rotation_order: None | str | Unset = UNSET,
    fps: float | None | Unset = UNSET,
    rig: None | str | Unset = UNSET,
) -> File | Problem | None:
    """Download a motion as BVH

     The clip as BVH: the uploaded bytes as they were (ASF/AMC uploads as converted BVH), or
    rewritten in another rotation order and/or frame rate, or performed by another `rig`.

    Args:
        motion_id (UUID):
        rotation_order (None | str | Unset): rewrite every joint in this Euler order
        fps (float | None | Unset): resample to this frame rate
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return sync_detailed(
        motion_id=motion_id,
        client=client,
        rotation_order=rotation_order,
        fps=fps,
        rig=rig,
    ).parsed


async def asyncio_detailed(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    rotation_order: None | str | Unset = UNSET,
    fps: float | None | Unset = UNSET,
    rig: None | str | Unset = UNSET,
) -> Response[File | Problem]:
    """Download a motion as BVH

     The clip as BVH: the uploaded bytes as they were (ASF/AMC uploads as converted BVH), or
    rewritten in another rotation order and/or frame rate, or performed by another `rig`.

    Args:
        motion_id (UUID):
        rotation_order (None | str | Unset): rewrite every joint in this Euler order
        fps (float | None | Unset): resample to this frame rate
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        motion_id=motion_id,
        rotation_order=rotation_order,
        fps=fps,
        rig=rig,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    rotation_order: None | str | Unset = UNSET,
    fps: float | None | Unset = UNSET,
    rig: None | str | Unset = UNSET,
) -> File | Problem | None:
    """Download a motion as BVH

     The clip as BVH: the uploaded bytes as they were (ASF/AMC uploads as converted BVH), or
    rewritten in another rotation order and/or frame rate, or performed by another `rig`.

    Args:
        motion_id (UUID):
        rotation_order (None | str | Unset): rewrite every joint in this Euler order
        fps (float | None | Unset): resample to this frame rate
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return (
        await asyncio_detailed(
            motion_id=motion_id,
            client=client,
            rotation_order=rotation_order,
            fps=fps,
            rig=rig,
        )
    ).parsed
