from http import HTTPStatus
from io import BytesIO
from typing import Any, cast

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.command_request import CommandRequest
from ...models.problem import Problem
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    *,
    body: CommandRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
    prefer: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(accept, Unset):
        headers["accept"] = accept

    if not isinstance(prefer, Unset):
        headers["prefer"] = prefer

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
        "url": "/v1/commands",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Any | File | Problem | None:
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

        return response_200

    if response.status_code == 202:
        response_202 = cast(Any, None)
        return response_202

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

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Any | File | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: CommandRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
    prefer: None | str | Unset = UNSET,
) -> Response[Any | File | Problem]:
    """Play a command script or plan: the motion, its plan and quality, or a job

     Each character has a `script` (English or Chinese: "walk four steps to A, then run to
    B", "走四步到达点A") or a `plan` (the JSON a script becomes), and starts at `start` facing
    `heading`; `scene` names the points scripts mention; `model_set` (id or name) or `models`
    (action -> model id) say what plays each action. An entry without a `name` may script
    several characters by name ("A walks to P; B waves", "A走到P；B挥手"): each is one motion,
    as if it had its own entry; an entry with only a `name` declares a character for such a
    script (its start and heading; scripts then name declared characters only). Scripts are
    checked first: an unknown word, action, point or character is a 422
    `/problems/invalid-command` with the entry (`character`), the offset, the word and what is
    understood there (a plan's errors carry its JSON `path`).

    A command of at most `MOTIONMODEL_MAX_SYNC_COMMAND_STEPS` estimated steps over all
    characters (24 by default: counted steps as given, a target's distance over 0.5 m, two
    steps a second of a duration) plays in the request: the motion in the format of
    `?format=` or `Accept`, with the plans, timelines and per-segment quality reports in the
    `X-MotionModel-Command` header; `?format=json` stores the motions and answers that JSON
    with their links. A target the steps cannot reach or an unnatural result is a 422 at the
    words. A longer command, or any with `Prefer: respond-async`, is `202` with a job
    (`Location`) whose result lists the stored motions; nothing is stored for one that fails.

    Args:
        format_ (None | str | Unset): bvh (one character), glb (every character), zip (one BVH per
            character), or json (plans, timelines, quality reports and links to the stored motions)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): application/x-bvh, model/gltf-binary, ...
        prefer (None | str | Unset): `respond-async` runs the command as a job whatever its length
        body (CommandRequest): What to play: the scene's named points, the characters (see
            `CharacterCommand`: one
            script may play several), and the models (a set, or one model per action).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | File | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
        prefer=prefer,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: CommandRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
    prefer: None | str | Unset = UNSET,
) -> Any | File | Problem | None:
    """Play a command script or plan: the motion, its plan and quality, or a job

     Each character has a `script` (English or Chinese: "walk four steps to A, then run to
    B", "走四步到达点A") or a `plan` (the JSON a script becomes), and starts at `start` facing
    `heading`; `scene` names the points scripts mention; `model_set` (id or name) or `models`
    (action -> model id) say what plays each action. An entry without a `name` may script
    several characters by name ("A walks to P; B waves", "A走到P；B挥手"): each is one motion,
    as if it had its own entry; an entry with only a `name` declares a character for such a
    script (its start and heading; scripts then name declared characters only). Scripts are
    checked first: an unknown word, action, point or character is a 422
    `/problems/invalid-command` with the entry (`character`), the offset, the word and what is
    understood there (a plan's errors carry its JSON `path`).

    A command of at most `MOTIONMODEL_MAX_SYNC_COMMAND_STEPS` estimated steps over all
    characters (24 by default: counted steps as given, a target's distance over 0.5 m, two
    steps a second of a duration) plays in the request: the motion in the format of
    `?format=` or `Accept`, with the plans, timelines and per-segment quality reports in the
    `X-MotionModel-Command` header; `?format=json` stores the motions and answers that JSON
    with their links. A target the steps cannot reach or an unnatural result is a 422 at the
    words. A longer command, or any with `Prefer: respond-async`, is `202` with a job
    (`Location`) whose result lists the stored motions; nothing is stored for one that fails.

    Args:
        format_ (None | str | Unset): bvh (one character), glb (every character), zip (one BVH per
            character), or json (plans, timelines, quality reports and links to the stored motions)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): application/x-bvh, model/gltf-binary, ...
        prefer (None | str | Unset): `respond-async` runs the command as a job whatever its length
        body (CommandRequest): What to play: the scene's named points, the characters (see
            `CharacterCommand`: one
            script may play several), and the models (a set, or one model per action).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | File | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
        prefer=prefer,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: CommandRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
    prefer: None | str | Unset = UNSET,
) -> Response[Any | File | Problem]:
    """Play a command script or plan: the motion, its plan and quality, or a job

     Each character has a `script` (English or Chinese: "walk four steps to A, then run to
    B", "走四步到达点A") or a `plan` (the JSON a script becomes), and starts at `start` facing
    `heading`; `scene` names the points scripts mention; `model_set` (id or name) or `models`
    (action -> model id) say what plays each action. An entry without a `name` may script
    several characters by name ("A walks to P; B waves", "A走到P；B挥手"): each is one motion,
    as if it had its own entry; an entry with only a `name` declares a character for such a
    script (its start and heading; scripts then name declared characters only). Scripts are
    checked first: an unknown word, action, point or character is a 422
    `/problems/invalid-command` with the entry (`character`), the offset, the word and what is
    understood there (a plan's errors carry its JSON `path`).

    A command of at most `MOTIONMODEL_MAX_SYNC_COMMAND_STEPS` estimated steps over all
    characters (24 by default: counted steps as given, a target's distance over 0.5 m, two
    steps a second of a duration) plays in the request: the motion in the format of
    `?format=` or `Accept`, with the plans, timelines and per-segment quality reports in the
    `X-MotionModel-Command` header; `?format=json` stores the motions and answers that JSON
    with their links. A target the steps cannot reach or an unnatural result is a 422 at the
    words. A longer command, or any with `Prefer: respond-async`, is `202` with a job
    (`Location`) whose result lists the stored motions; nothing is stored for one that fails.

    Args:
        format_ (None | str | Unset): bvh (one character), glb (every character), zip (one BVH per
            character), or json (plans, timelines, quality reports and links to the stored motions)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): application/x-bvh, model/gltf-binary, ...
        prefer (None | str | Unset): `respond-async` runs the command as a job whatever its length
        body (CommandRequest): What to play: the scene's named points, the characters (see
            `CharacterCommand`: one
            script may play several), and the models (a set, or one model per action).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | File | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
        format_=format_,
        rig=rig,
        accept=accept,
        prefer=prefer,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: CommandRequest,
    format_: None | str | Unset = UNSET,
    rig: None | str | Unset = UNSET,
    accept: None | str | Unset = UNSET,
    prefer: None | str | Unset = UNSET,
) -> Any | File | Problem | None:
    """Play a command script or plan: the motion, its plan and quality, or a job

     Each character has a `script` (English or Chinese: "walk four steps to A, then run to
    B", "走四步到达点A") or a `plan` (the JSON a script becomes), and starts at `start` facing
    `heading`; `scene` names the points scripts mention; `model_set` (id or name) or `models`
    (action -> model id) say what plays each action. An entry without a `name` may script
    several characters by name ("A walks to P; B waves", "A走到P；B挥手"): each is one motion,
    as if it had its own entry; an entry with only a `name` declares a character for such a
    script (its start and heading; scripts then name declared characters only). Scripts are
    checked first: an unknown word, action, point or character is a 422
    `/problems/invalid-command` with the entry (`character`), the offset, the word and what is
    understood there (a plan's errors carry its JSON `path`).

    A command of at most `MOTIONMODEL_MAX_SYNC_COMMAND_STEPS` estimated steps over all
    characters (24 by default: counted steps as given, a target's distance over 0.5 m, two
    steps a second of a duration) plays in the request: the motion in the format of
    `?format=` or `Accept`, with the plans, timelines and per-segment quality reports in the
    `X-MotionModel-Command` header; `?format=json` stores the motions and answers that JSON
    with their links. A target the steps cannot reach or an unnatural result is a 422 at the
    words. A longer command, or any with `Prefer: respond-async`, is `202` with a job
    (`Location`) whose result lists the stored motions; nothing is stored for one that fails.

    Args:
        format_ (None | str | Unset): bvh (one character), glb (every character), zip (one BVH per
            character), or json (plans, timelines, quality reports and links to the stored motions)
        rig (None | str | Unset): perform the motion on this rig: `builtin:<name>` (GET /v1/rigs
            lists them) or an uploaded rig's id; the joints are matched by name and body part, feet
            that were planted stay planted
        accept (None | str | Unset): application/x-bvh, model/gltf-binary, ...
        prefer (None | str | Unset): `respond-async` runs the command as a job whatever its length
        body (CommandRequest): What to play: the scene's named points, the characters (see
            `CharacterCommand`: one
            script may play several), and the models (a set, or one model per action).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | File | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            format_=format_,
            rig=rig,
            accept=accept,
            prefer=prefer,
        )
    ).parsed
