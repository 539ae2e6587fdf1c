from __future__ import annotations

from fastapi import APIRouter, Depends, Path

from app.auth import service
from app.auth.deps import admin
from app.auth.schemas import KeyCreated, KeyIn, KeyOut
from app.deps import SessionDep
from app.errors import ERROR_RESPONSES

router = APIRouter(prefix="/api/v1/keys", tags=["keys"], responses=ERROR_RESPONSES, dependencies=[Depends(admin)])


@router.post("", response_model=KeyCreated, status_code=201, summary="Create an API key (admin); the key is shown once")
def create_key(db: SessionDep, body: KeyIn) -> KeyCreated:
    row, key = service.create_key(db, body.role, body.name)
    return KeyCreated(**KeyOut.model_validate(row).model_dump(), key=key)


@router.get("", response_model=list[KeyOut], summary="List API keys (admin; hashes and keys are never shown)")
def list_keys(db: SessionDep) -> list[KeyOut]:
    return [KeyOut.model_validate(k) for k in service.list_keys(db)]


@router.delete("/{key_id}", response_model=KeyOut, summary="Revoke an API key (admin)")
def revoke_key(db: SessionDep, key_id: int = Path(ge=1)) -> KeyOut:
    return KeyOut.model_validate(service.revoke_key(db, key_id))
