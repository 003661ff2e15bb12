"""Rigidity of contact networks: the (k, l) pebble game and rigid clusters (SPEC.md section 2)."""

from .pebble import PebbleGameResult, check_kl, pebble_game

__all__ = ["pebble_game", "PebbleGameResult", "check_kl"]
