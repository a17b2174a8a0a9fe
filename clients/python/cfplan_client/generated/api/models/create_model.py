from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.create_model_units import CreateModelUnits
from ...models.created import Created
from ...models.polyhedron_data import PolyhedronData
from ...models.problem import Problem
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    *,
    body: PolyhedronData,
    name: str | Unset = UNSET,
    units: CreateModelUnits | Unset = UNSET,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    params: dict[str, Any] = {}

    params["name"] = name

    json_units: str | Unset = UNSET
    if not isinstance(units, Unset):
        json_units = units.value

    params["units"] = json_units


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/models",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Created | Problem | None:
    if response.status_code == 201:
        response_201 = Created.from_dict(response.json())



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
    body: PolyhedronData,
    name: str | Unset = UNSET,
    units: CreateModelUnits | Unset = UNSET,

) -> Response[Created | Problem]:
    """ Validates and stores a polyhedral model: JSON (`{"vertices": [[x,y,z]…], "faces":
    [[i,j,k…]…], "face_names": {…}}`, as `fixtures/models/*.json`, taken as written), or a
    mesh — OBJ (`model/obj`), STL binary or ASCII (`model/stl`), OFF (`model/x-off`) — whose
    triangles are welded and merged into polygonal faces. `?units=mm` converts coordinates
    written in millimetres (or `cm`, `in`) to metres. A mesh that is not a valid polyhedron
    (open, non-manifold, a non-planar face, …) is answered 422 with the element named; the
    stored model is the cleaned-up one, in metres, as JSON.

    Args:
        name (str | Unset):
        units (CreateModelUnits | Unset): The length unit of a model's coordinates.
        body (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex
            indices counter-clockwise seen from outside) and optional face names (name to face index).
            Example: {'face_names': {'bottom': 0}, 'faces': [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2,
            3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
     """


    kwargs = _get_kwargs(
        body=body,
name=name,
units=units,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient,
    body: PolyhedronData,
    name: str | Unset = UNSET,
    units: CreateModelUnits | Unset = UNSET,

) -> Created | Problem | None:
    """ Validates and stores a polyhedral model: JSON (`{"vertices": [[x,y,z]…], "faces":
    [[i,j,k…]…], "face_names": {…}}`, as `fixtures/models/*.json`, taken as written), or a
    mesh — OBJ (`model/obj`), STL binary or ASCII (`model/stl`), OFF (`model/x-off`) — whose
    triangles are welded and merged into polygonal faces. `?units=mm` converts coordinates
    written in millimetres (or `cm`, `in`) to metres. A mesh that is not a valid polyhedron
    (open, non-manifold, a non-planar face, …) is answered 422 with the element named; the
    stored model is the cleaned-up one, in metres, as JSON.

    Args:
        name (str | Unset):
        units (CreateModelUnits | Unset): The length unit of a model's coordinates.
        body (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex
            indices counter-clockwise seen from outside) and optional face names (name to face index).
            Example: {'face_names': {'bottom': 0}, 'faces': [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2,
            3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return sync_detailed(
        client=client,
body=body,
name=name,
units=units,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: PolyhedronData,
    name: str | Unset = UNSET,
    units: CreateModelUnits | Unset = UNSET,

) -> Response[Created | Problem]:
    """ Validates and stores a polyhedral model: JSON (`{"vertices": [[x,y,z]…], "faces":
    [[i,j,k…]…], "face_names": {…}}`, as `fixtures/models/*.json`, taken as written), or a
    mesh — OBJ (`model/obj`), STL binary or ASCII (`model/stl`), OFF (`model/x-off`) — whose
    triangles are welded and merged into polygonal faces. `?units=mm` converts coordinates
    written in millimetres (or `cm`, `in`) to metres. A mesh that is not a valid polyhedron
    (open, non-manifold, a non-planar face, …) is answered 422 with the element named; the
    stored model is the cleaned-up one, in metres, as JSON.

    Args:
        name (str | Unset):
        units (CreateModelUnits | Unset): The length unit of a model's coordinates.
        body (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex
            indices counter-clockwise seen from outside) and optional face names (name to face index).
            Example: {'face_names': {'bottom': 0}, 'faces': [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2,
            3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Created | Problem]
     """


    kwargs = _get_kwargs(
        body=body,
name=name,
units=units,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient,
    body: PolyhedronData,
    name: str | Unset = UNSET,
    units: CreateModelUnits | Unset = UNSET,

) -> Created | Problem | None:
    """ Validates and stores a polyhedral model: JSON (`{"vertices": [[x,y,z]…], "faces":
    [[i,j,k…]…], "face_names": {…}}`, as `fixtures/models/*.json`, taken as written), or a
    mesh — OBJ (`model/obj`), STL binary or ASCII (`model/stl`), OFF (`model/x-off`) — whose
    triangles are welded and merged into polygonal faces. `?units=mm` converts coordinates
    written in millimetres (or `cm`, `in`) to metres. A mesh that is not a valid polyhedron
    (open, non-manifold, a non-planar face, …) is answered 422 with the element named; the
    stored model is the cleaned-up one, in metres, as JSON.

    Args:
        name (str | Unset):
        units (CreateModelUnits | Unset): The length unit of a model's coordinates.
        body (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex
            indices counter-clockwise seen from outside) and optional face names (name to face index).
            Example: {'face_names': {'bottom': 0}, 'faces': [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2,
            3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Created | Problem
     """


    return (await asyncio_detailed(
        client=client,
body=body,
name=name,
units=units,

    )).parsed
