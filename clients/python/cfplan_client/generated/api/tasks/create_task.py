from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.created import Created
from ...models.explicit_path_task_body import ExplicitPathTaskBody
from ...models.planning_task_body import PlanningTaskBody
from ...models.problem import Problem
from typing import cast



def _get_kwargs(
    *,
    body: ExplicitPathTaskBody | PlanningTaskBody,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/tasks",
    }

    
    if isinstance(body, ExplicitPathTaskBody):
        _kwargs["json"] = body.to_dict()
    else:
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

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())



        return response_413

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
    *,
    client: AuthenticatedClient,
    body: ExplicitPathTaskBody | PlanningTaskBody,

) -> Response[Created | Problem]:
    """ Submits a task. The body is checked (form, magnitudes, contact formation indices) at once;
    the generation runs in the worker pool. Watch the task with `GET /v1/tasks/{id}` or its
    events.

    Args:
        body (ExplicitPathTaskBody | PlanningTaskBody): A task as posted (documentation of the
            request body), in one of two forms recognised by
            their keys: an explicit path (has `path`, exactly as
            `fixtures/cube_corner_demonstration.json`) or a planning task (has `models`, `start`,
            `goal`, exactly as `fixtures/cube_corner.json`). Both refuse unknown fields.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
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
    body: ExplicitPathTaskBody | PlanningTaskBody,

) -> Created | Problem | None:
    """ Submits a task. The body is checked (form, magnitudes, contact formation indices) at once;
    the generation runs in the worker pool. Watch the task with `GET /v1/tasks/{id}` or its
    events.

    Args:
        body (ExplicitPathTaskBody | PlanningTaskBody): A task as posted (documentation of the
            request body), in one of two forms recognised by
            their keys: an explicit path (has `path`, exactly as
            `fixtures/cube_corner_demonstration.json`) or a planning task (has `models`, `start`,
            `goal`, exactly as `fixtures/cube_corner.json`). Both refuse unknown fields.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: ExplicitPathTaskBody | PlanningTaskBody,

) -> Response[Created | Problem]:
    """ Submits a task. The body is checked (form, magnitudes, contact formation indices) at once;
    the generation runs in the worker pool. Watch the task with `GET /v1/tasks/{id}` or its
    events.

    Args:
        body (ExplicitPathTaskBody | PlanningTaskBody): A task as posted (documentation of the
            request body), in one of two forms recognised by
            their keys: an explicit path (has `path`, exactly as
            `fixtures/cube_corner_demonstration.json`) or a planning task (has `models`, `start`,
            `goal`, exactly as `fixtures/cube_corner.json`). Both refuse unknown fields.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient,
    body: ExplicitPathTaskBody | PlanningTaskBody,

) -> Created | Problem | None:
    """ Submits a task. The body is checked (form, magnitudes, contact formation indices) at once;
    the generation runs in the worker pool. Watch the task with `GET /v1/tasks/{id}` or its
    events.

    Args:
        body (ExplicitPathTaskBody | PlanningTaskBody): A task as posted (documentation of the
            request body), in one of two forms recognised by
            their keys: an explicit path (has `path`, exactly as
            `fixtures/cube_corner_demonstration.json`) or a planning task (has `models`, `start`,
            `goal`, exactly as `fixtures/cube_corner.json`). Both refuse unknown fields.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
