"""Every POST route's OpenAPI entry carries one whole-request example (app/openapi_examples.py), and each is sent as
it stands to the seeded store on both engines: a 2xx, or the example is wrong."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from app.openapi_examples import PATH_PARAMETERS

OPENAPI = create_app().openapi()
POSTS = sorted(p for p, ops in OPENAPI["paths"].items() if "post" in ops)
NO_BODY = {"/api/v1/derivatives/suspects/{flag_id}/review"}  # a review names its flag in the path and sends nothing


def _example(path: str) -> tuple[str, Any]:
    content = OPENAPI["paths"][path]["post"]["requestBody"]["content"]
    [(media, example)] = [(m, c["example"]) for m, c in content.items() if "example" in c]
    return media, example


def test_every_post_route_with_a_body_has_one_example() -> None:
    assert set(POSTS) - NO_BODY, POSTS
    for path in POSTS:
        if path in NO_BODY:
            assert "requestBody" not in OPENAPI["paths"][path]["post"]
            continue
        _example(path)


@pytest.mark.parametrize("path", [p for p in POSTS if p not in NO_BODY])
def test_the_example_is_answered_with_success(path: str, seeded: Any, client: TestClient) -> None:
    media, example = _example(path)
    url = path.format(**PATH_PARAMETERS.get(path, {}))
    if media == "application/json":
        r = client.post(url, json=example)
    elif media == "multipart/form-data":
        props = OPENAPI["paths"][path]["post"]["requestBody"]["content"][media]["schema"]
        props = OPENAPI["components"]["schemas"][props["$ref"].rsplit("/", 1)[-1]]["properties"] if "$ref" in props \
            else props.get("properties", {})
        files = {k: (f"example-{k}.txt", str(v).encode()) for k, v in example.items()
                 if props.get(k, {}).get("format") == "binary" or k == "file"}
        r = client.post(url, files=files, data={k: v for k, v in example.items() if k not in files})
    else:
        r = client.post(url, content=str(example).encode(), headers={"Content-Type": media})
    assert 200 <= r.status_code < 300, (path, r.status_code, r.text[:1000])
