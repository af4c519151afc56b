from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.rig_detail import RigDetail
from ...models.upload_rig_body import UploadRigBody
from ...types import Response


def _get_kwargs(
    *,
    body: UploadRigBody,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/rigs",
    }

    _kwargs["files"] = body.to_multipart()

    headers["Content-Type"] = "multipart/form-data; boundary=+++"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | RigDetail | None:
    if response.status_code == 201:
        response_201 = RigDetail.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | RigDetail]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadRigBody,
) -> Response[Problem | RigDetail]:
    """Upload a rig

     Upload a skeleton to receive motion on: a BVH (its hierarchy; the MOTION section may be
    empty or left out: then undriven joints hold the rest pose, else the first frame) or a GLB
    (its first skin's joints and bind pose). The joints are matched to body parts by their
    names (Bandai, CMU, Mixamo, Perception Neuron, iClone, ASF, Unreal) and the torso's
    structure; `joint_map` names the rest. A file that is malformed (file, line and reason in
    `errors`), a map naming joints the rig lacks, or a rig without a joint for every required
    part (hips, chest, head, upper arms, forearms, hands, thighs, shins, feet) is a 422, and
    nothing is stored. Then ask any output with `rig=<id>`.
    `curl -H "Authorization: Bearer $KEY" -F file=@character.bvh .../v1/rigs`

    Args:
        body (UploadRigBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | RigDetail]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: UploadRigBody,
) -> Problem | RigDetail | None:
    """Upload a rig

     Upload a skeleton to receive motion on: a BVH (its hierarchy; the MOTION section may be
    empty or left out: then undriven joints hold the rest pose, else the first frame) or a GLB
    (its first skin's joints and bind pose). The joints are matched to body parts by their
    names (Bandai, CMU, Mixamo, Perception Neuron, iClone, ASF, Unreal) and the torso's
    structure; `joint_map` names the rest. A file that is malformed (file, line and reason in
    `errors`), a map naming joints the rig lacks, or a rig without a joint for every required
    part (hips, chest, head, upper arms, forearms, hands, thighs, shins, feet) is a 422, and
    nothing is stored. Then ask any output with `rig=<id>`.
    `curl -H "Authorization: Bearer $KEY" -F file=@character.bvh .../v1/rigs`

    Args:
        body (UploadRigBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | RigDetail
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadRigBody,
) -> Response[Problem | RigDetail]:
    """Upload a rig

     Upload a skeleton to receive motion on: a BVH (its hierarchy; the MOTION section may be
    empty or left out: then undriven joints hold the rest pose, else the first frame) or a GLB
    (its first skin's joints and bind pose). The joints are matched to body parts by their
    names (Bandai, CMU, Mixamo, Perception Neuron, iClone, ASF, Unreal) and the torso's
    structure; `joint_map` names the rest. A file that is malformed (file, line and reason in
    `errors`), a map naming joints the rig lacks, or a rig without a joint for every required
    part (hips, chest, head, upper arms, forearms, hands, thighs, shins, feet) is a 422, and
    nothing is stored. Then ask any output with `rig=<id>`.
    `curl -H "Authorization: Bearer $KEY" -F file=@character.bvh .../v1/rigs`

    Args:
        body (UploadRigBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | RigDetail]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: UploadRigBody,
) -> Problem | RigDetail | None:
    """Upload a rig

     Upload a skeleton to receive motion on: a BVH (its hierarchy; the MOTION section may be
    empty or left out: then undriven joints hold the rest pose, else the first frame) or a GLB
    (its first skin's joints and bind pose). The joints are matched to body parts by their
    names (Bandai, CMU, Mixamo, Perception Neuron, iClone, ASF, Unreal) and the torso's
    structure; `joint_map` names the rest. A file that is malformed (file, line and reason in
    `errors`), a map naming joints the rig lacks, or a rig without a joint for every required
    part (hips, chest, head, upper arms, forearms, hands, thighs, shins, feet) is a 422, and
    nothing is stored. Then ask any output with `rig=<id>`.
    `curl -H "Authorization: Bearer $KEY" -F file=@character.bvh .../v1/rigs`

    Args:
        body (UploadRigBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | RigDetail
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
