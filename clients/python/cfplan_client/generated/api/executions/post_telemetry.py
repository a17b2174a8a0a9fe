from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.problem import Problem
from ...models.telemetry_accepted import TelemetryAccepted
from ...models.telemetry_record_input import TelemetryRecordInput
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: list[TelemetryRecordInput],

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/executions/{id}/telemetry".format(id=quote(str(id), safe=""),),
    }

    _kwargs["json"] = []
    for body_item_data in body:
        body_item = body_item_data.to_dict()
        _kwargs["json"].append(body_item)



    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | TelemetryAccepted | None:
    if response.status_code == 200:
        response_200 = TelemetryAccepted.from_dict(response.json())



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

    if response.status_code == 500:
        response_500 = Problem.from_dict(response.json())



        return response_500

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | TelemetryAccepted]:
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
    body: list[TelemetryRecordInput],

) -> Response[Problem | TelemetryAccepted]:
    """ Appends a batch of telemetry records: NDJSON (one object per line) or a JSON array. Each
    record is an object with at least an integer `tick` (unique per execution; a resent tick
    replaces the earlier record) — the executor sends `seq`, `t`, measured pose, twist and
    wrench, the recognised and the planned CF and the tracking errors.

    Args:
        id (str):
        body (list[TelemetryRecordInput]):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | TelemetryAccepted]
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
    body: list[TelemetryRecordInput],

) -> Problem | TelemetryAccepted | None:
    """ Appends a batch of telemetry records: NDJSON (one object per line) or a JSON array. Each
    record is an object with at least an integer `tick` (unique per execution; a resent tick
    replaces the earlier record) — the executor sends `seq`, `t`, measured pose, twist and
    wrench, the recognised and the planned CF and the tracking errors.

    Args:
        id (str):
        body (list[TelemetryRecordInput]):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | TelemetryAccepted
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
    body: list[TelemetryRecordInput],

) -> Response[Problem | TelemetryAccepted]:
    """ Appends a batch of telemetry records: NDJSON (one object per line) or a JSON array. Each
    record is an object with at least an integer `tick` (unique per execution; a resent tick
    replaces the earlier record) — the executor sends `seq`, `t`, measured pose, twist and
    wrench, the recognised and the planned CF and the tracking errors.

    Args:
        id (str):
        body (list[TelemetryRecordInput]):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | TelemetryAccepted]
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
    body: list[TelemetryRecordInput],

) -> Problem | TelemetryAccepted | None:
    """ Appends a batch of telemetry records: NDJSON (one object per line) or a JSON array. Each
    record is an object with at least an integer `tick` (unique per execution; a resent tick
    replaces the earlier record) — the executor sends `seq`, `t`, measured pose, twist and
    wrench, the recognised and the planned CF and the tracking errors.

    Args:
        id (str):
        body (list[TelemetryRecordInput]):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | TelemetryAccepted
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,

    )).parsed
