from http import HTTPStatus
from io import BytesIO
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.synthesize_request import SynthesizeRequest
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    model_id: UUID,
    *,
    body: SynthesizeRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(accept, Unset):
        headers["accept"] = accept

    params: dict[str, Any] = {}

    json_format_: None | str | Unset
    if isinstance(format_, Unset):
        json_format_ = UNSET
    else:
        json_format_ = format_
    params["format"] = json_format_

    json_rig: None | str | Unset
    if isinstance(rig, Unset):
        json_rig = UNSET
    else:
        json_rig = rig
    params["rig"] = json_rig

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/models/{model_id}/synthesize".format(
            model_id=quote(str(model_id), safe=""),
        ),
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> File | Problem | None:
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 406:
        response_406 = Problem.from_dict(response.json())

        return response_406

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if response.status_code == 504:
        response_504 = Problem.from_dict(response.json())

        return response_504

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
    model_id: UUID,
    *,
    client: AuthenticatedClient,
    body: SynthesizeRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
) -> Response[File | Problem]:
    """Synthesise a motion as BVH, GLB, FBX, GIF, PNG or a zip of BVH

     Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed; so is a target the model's steps cannot reach ("4 steps reach at most 4.1 m").
    Every output is judged against the model's training takes (acceleration p99 of the pelvis
    and of all joints, foot skating, plant drift, Mahalanobis, constraint residuals): one that
    fails is a 422 `/problems/unnatural-motion` carrying the report, unless `allow_unnatural`.
    The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis distance,
    constraint errors and the quality report as JSON; `?format=json` (or `Accept:
    application/json`) answers that JSON alone, with `links.viewer`, the /viewer page playing
    this very synthesis. Otherwise the format is `?format=` or the best
    match of `Accept`: BVH (character 1), GLB (every character, skinned and animated), FBX
    (the same, by Blender: a 503 with Retry-After when every converter is busy, 504 past the
    time limit), a GIF or PNG preview, or a zip of one BVH per character; anything else is a
    406. With `rig`, every character is performed by that rig (its joints, names and
    proportions; planted feet stay planted).

    Args:
        model_id (UUID):
        format_ (None | str | Unset): bvh (default), glb, fbx, gif, png, zip (one BVH per
            character), or json (the facts and quality report alone)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): model/gltf-binary, model/vnd.autodesk.fbx, application/x-bvh,
            image/gif, ...
        body (SynthesizeRequest): What to synthesise. Knobs, then raw alpha/beta (leading
            components), else a prior draw
            with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        model_id=model_id,
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    model_id: UUID,
    *,
    client: AuthenticatedClient,
    body: SynthesizeRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
) -> File | Problem | None:
    """Synthesise a motion as BVH, GLB, FBX, GIF, PNG or a zip of BVH

     Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed; so is a target the model's steps cannot reach ("4 steps reach at most 4.1 m").
    Every output is judged against the model's training takes (acceleration p99 of the pelvis
    and of all joints, foot skating, plant drift, Mahalanobis, constraint residuals): one that
    fails is a 422 `/problems/unnatural-motion` carrying the report, unless `allow_unnatural`.
    The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis distance,
    constraint errors and the quality report as JSON; `?format=json` (or `Accept:
    application/json`) answers that JSON alone, with `links.viewer`, the /viewer page playing
    this very synthesis. Otherwise the format is `?format=` or the best
    match of `Accept`: BVH (character 1), GLB (every character, skinned and animated), FBX
    (the same, by Blender: a 503 with Retry-After when every converter is busy, 504 past the
    time limit), a GIF or PNG preview, or a zip of one BVH per character; anything else is a
    406. With `rig`, every character is performed by that rig (its joints, names and
    proportions; planted feet stay planted).

    Args:
        model_id (UUID):
        format_ (None | str | Unset): bvh (default), glb, fbx, gif, png, zip (one BVH per
            character), or json (the facts and quality report alone)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): model/gltf-binary, model/vnd.autodesk.fbx, application/x-bvh,
            image/gif, ...
        body (SynthesizeRequest): What to synthesise. Knobs, then raw alpha/beta (leading
            components), else a prior draw
            with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return sync_detailed(
        model_id=model_id,
        client=client,
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
    ).parsed


async def asyncio_detailed(
    model_id: UUID,
    *,
    client: AuthenticatedClient,
    body: SynthesizeRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
) -> Response[File | Problem]:
    """Synthesise a motion as BVH, GLB, FBX, GIF, PNG or a zip of BVH

     Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed; so is a target the model's steps cannot reach ("4 steps reach at most 4.1 m").
    Every output is judged against the model's training takes (acceleration p99 of the pelvis
    and of all joints, foot skating, plant drift, Mahalanobis, constraint residuals): one that
    fails is a 422 `/problems/unnatural-motion` carrying the report, unless `allow_unnatural`.
    The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis distance,
    constraint errors and the quality report as JSON; `?format=json` (or `Accept:
    application/json`) answers that JSON alone, with `links.viewer`, the /viewer page playing
    this very synthesis. Otherwise the format is `?format=` or the best
    match of `Accept`: BVH (character 1), GLB (every character, skinned and animated), FBX
    (the same, by Blender: a 503 with Retry-After when every converter is busy, 504 past the
    time limit), a GIF or PNG preview, or a zip of one BVH per character; anything else is a
    406. With `rig`, every character is performed by that rig (its joints, names and
    proportions; planted feet stay planted).

    Args:
        model_id (UUID):
        format_ (None | str | Unset): bvh (default), glb, fbx, gif, png, zip (one BVH per
            character), or json (the facts and quality report alone)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): model/gltf-binary, model/vnd.autodesk.fbx, application/x-bvh,
            image/gif, ...
        body (SynthesizeRequest): What to synthesise. Knobs, then raw alpha/beta (leading
            components), else a prior draw
            with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        model_id=model_id,
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    model_id: UUID,
    *,
    client: AuthenticatedClient,
    body: SynthesizeRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
) -> File | Problem | None:
    """Synthesise a motion as BVH, GLB, FBX, GIF, PNG or a zip of BVH

     Synchronously: knobs (`{"speed": 1.2}`), raw `alpha`/`beta`, or a prior draw (`seed`),
    `cycles` or `steps`, and constraints (`to` [x, z] metres, end `heading` degrees,
    `duration` seconds). The root starts above `start` facing `start_heading` (default the
    origin, +Z). Unknown knobs and values outside a knob's range are a 422 naming what is
    allowed; so is a target the model's steps cannot reach ("4 steps reach at most 4.1 m").
    Every output is judged against the model's training takes (acceleration p99 of the pelvis
    and of all joints, foot skating, plant drift, Mahalanobis, constraint residuals): one that
    fails is a 422 `/problems/unnatural-motion` carrying the report, unless `allow_unnatural`.
    The header `X-MotionModel-Synthesis` carries frames, pieces, the Mahalanobis distance,
    constraint errors and the quality report as JSON; `?format=json` (or `Accept:
    application/json`) answers that JSON alone, with `links.viewer`, the /viewer page playing
    this very synthesis. Otherwise the format is `?format=` or the best
    match of `Accept`: BVH (character 1), GLB (every character, skinned and animated), FBX
    (the same, by Blender: a 503 with Retry-After when every converter is busy, 504 past the
    time limit), a GIF or PNG preview, or a zip of one BVH per character; anything else is a
    406. With `rig`, every character is performed by that rig (its joints, names and
    proportions; planted feet stay planted).

    Args:
        model_id (UUID):
        format_ (None | str | Unset): bvh (default), glb, fbx, gif, png, zip (one BVH per
            character), or json (the facts and quality report alone)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): model/gltf-binary, model/vnd.autodesk.fbx, application/x-bvh,
            image/gif, ...
        body (SynthesizeRequest): What to synthesise. Knobs, then raw alpha/beta (leading
            components), else a prior draw
            with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return (
        await asyncio_detailed(
            model_id=model_id,
            client=client,
            body=body,
            format_=format_,
            rig=rig,
            accept=accept,
        )
    ).parsed
