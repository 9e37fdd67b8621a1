"""The independent checker of des-auv certificates and the theorems it checks, shipped with
the wheel as the data package ``des_auv.proofs`` (``des-auv prove``'s default checker).
Nothing here is imported by des_auv: the checker runs as its own process."""
