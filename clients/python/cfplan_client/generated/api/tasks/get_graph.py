from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.contact_state_graph import ContactStateGraph
from ...models.graph_format import GraphFormat
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: str,
    *,
    format_: GraphFormat | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/tasks/{id}/graph".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ContactStateGraph | Problem | None:
    if response.status_code == 200:
        response_200 = ContactStateGraph.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ContactStateGraph | Problem]:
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
    format_: GraphFormat | Unset = UNSET,

) -> Response[ContactStateGraph | Problem]:
    """ The task's contact state graph, as generated when the task ran (planning tasks;
    explicit-path tasks skip graph generation and answer 404). `?format=dot` gives Graphviz
    DOT.

    Args:
        id (str):
        format_ (GraphFormat | Unset): The forms of a contact state graph.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ContactStateGraph | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
format_=format_,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: GraphFormat | Unset = UNSET,

) -> ContactStateGraph | Problem | None:
    """ The task's contact state graph, as generated when the task ran (planning tasks;
    explicit-path tasks skip graph generation and answer 404). `?format=dot` gives Graphviz
    DOT.

    Args:
        id (str):
        format_ (GraphFormat | Unset): The forms of a contact state graph.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ContactStateGraph | Problem
     """


    return sync_detailed(
        id=id,
client=client,
format_=format_,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: GraphFormat | Unset = UNSET,

) -> Response[ContactStateGraph | Problem]:
    """ The task's contact state graph, as generated when the task ran (planning tasks;
    explicit-path tasks skip graph generation and answer 404). `?format=dot` gives Graphviz
    DOT.

    Args:
        id (str):
        format_ (GraphFormat | Unset): The forms of a contact state graph.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ContactStateGraph | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
format_=format_,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: GraphFormat | Unset = UNSET,

) -> ContactStateGraph | Problem | None:
    """ The task's contact state graph, as generated when the task ran (planning tasks;
    explicit-path tasks skip graph generation and answer 404). `?format=dot` gives Graphviz
    DOT.

    Args:
        id (str):
        format_ (GraphFormat | Unset): The forms of a contact state graph.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ContactStateGraph | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
format_=format_,

    )).parsed
