# External-system adapters (issue 9).
