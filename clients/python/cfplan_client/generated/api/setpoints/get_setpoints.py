from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.problem import Problem
from ...models.setpoint_page import SetpointPage
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: str,
    *,
    from_: int | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["from"] = from_

    params["offset"] = offset

    params["limit"] = limit


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/tasks/{id}/setpoints".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | SetpointPage | None:
    if response.status_code == 200:
        response_200 = SetpointPage.from_dict(response.json())



        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())



        return response_409

    if response.status_code == 500:
        response_500 = Problem.from_dict(response.json())



        return response_500

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | SetpointPage]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    from_: int | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[Problem | SetpointPage]:
    """ The setpoints of a succeeded task, one per controller tick. By default an NDJSON stream
    (`application/x-ndjson`, one setpoint per line, from `?from=SEQ`); with
    `Accept: application/json` or `offset`/`limit`, a page `{items, offset, limit, total}`.
    The header `X-Setpoint-Count` gives the total either way.

    Args:
        id (str):
        from_ (int | Unset):
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SetpointPage]
     """


    kwargs = _get_kwargs(
        id=id,
from_=from_,
offset=offset,
limit=limit,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    from_: int | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Problem | SetpointPage | None:
    """ The setpoints of a succeeded task, one per controller tick. By default an NDJSON stream
    (`application/x-ndjson`, one setpoint per line, from `?from=SEQ`); with
    `Accept: application/json` or `offset`/`limit`, a page `{items, offset, limit, total}`.
    The header `X-Setpoint-Count` gives the total either way.

    Args:
        id (str):
        from_ (int | Unset):
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SetpointPage
     """


    return sync_detailed(
        id=id,
client=client,
from_=from_,
offset=offset,
limit=limit,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    from_: int | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Response[Problem | SetpointPage]:
    """ The setpoints of a succeeded task, one per controller tick. By default an NDJSON stream
    (`application/x-ndjson`, one setpoint per line, from `?from=SEQ`); with
    `Accept: application/json` or `offset`/`limit`, a page `{items, offset, limit, total}`.
    The header `X-Setpoint-Count` gives the total either way.

    Args:
        id (str):
        from_ (int | Unset):
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SetpointPage]
     """


    kwargs = _get_kwargs(
        id=id,
from_=from_,
offset=offset,
limit=limit,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    from_: int | Unset = UNSET,
    offset: int | Unset = UNSET,
    limit: int | Unset = UNSET,

) -> Problem | SetpointPage | None:
    """ The setpoints of a succeeded task, one per controller tick. By default an NDJSON stream
    (`application/x-ndjson`, one setpoint per line, from `?from=SEQ`); with
    `Accept: application/json` or `offset`/`limit`, a page `{items, offset, limit, total}`.
    The header `X-Setpoint-Count` gives the total either way.

    Args:
        id (str):
        from_ (int | Unset):
        offset (int | Unset):
        limit (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SetpointPage
     """


    return (await asyncio_detailed(
        id=id,
client=client,
from_=from_,
offset=offset,
limit=limit,

    )).parsed
