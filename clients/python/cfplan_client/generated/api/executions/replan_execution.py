from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.created import Created
from ...models.problem import Problem
from ...models.replan_request import ReplanRequest
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: ReplanRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/executions/{id}/replan".format(id=quote(str(id), safe=""),),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Created | Problem | None:
    if response.status_code == 202:
        response_202 = Created.from_dict(response.json())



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

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())



        return response_409

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())



        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())



        return response_422

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())



        return response_429

    if response.status_code == 500:
        response_500 = Problem.from_dict(response.json())



        return response_500

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Created | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient,
    body: ReplanRequest,

) -> Response[Created | Problem]:
    """ Replans a running execution: queues a task from the recognised CF `cf` at `pose` (with
    the fixed model at `fixed_pose`, if given) to the executed task's goal, and records it in
    the execution's `replans`. The executor then follows the new task's setpoints.

    Args:
        id (str):
        body (ReplanRequest): The body of `POST /v1/executions/{id}/replan`. Poses are of the
            moving object in the task
            frame (the nominal fixed model's frame), as everywhere in the API.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient,
    body: ReplanRequest,

) -> Created | Problem | None:
    """ Replans a running execution: queues a task from the recognised CF `cf` at `pose` (with
    the fixed model at `fixed_pose`, if given) to the executed task's goal, and records it in
    the execution's `replans`. The executor then follows the new task's setpoints.

    Args:
        id (str):
        body (ReplanRequest): The body of `POST /v1/executions/{id}/replan`. Poses are of the
            moving object in the task
            frame (the nominal fixed model's frame), as everywhere in the API.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return sync_detailed(
        id=id,
client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient,
    body: ReplanRequest,

) -> Response[Created | Problem]:
    """ Replans a running execution: queues a task from the recognised CF `cf` at `pose` (with
    the fixed model at `fixed_pose`, if given) to the executed task's goal, and records it in
    the execution's `replans`. The executor then follows the new task's setpoints.

    Args:
        id (str):
        body (ReplanRequest): The body of `POST /v1/executions/{id}/replan`. Poses are of the
            moving object in the task
            frame (the nominal fixed model's frame), as everywhere in the API.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient,
    body: ReplanRequest,

) -> Created | Problem | None:
    """ Replans a running execution: queues a task from the recognised CF `cf` at `pose` (with
    the fixed model at `fixed_pose`, if given) to the executed task's goal, and records it in
    the execution's `replans`. The executor then follows the new task's setpoints.

    Args:
        id (str):
        body (ReplanRequest): The body of `POST /v1/executions/{id}/replan`. Poses are of the
            moving object in the task
            frame (the nominal fixed model's frame), as everywhere in the API.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,

    )).parsed
