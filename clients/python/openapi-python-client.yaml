# Settings of openapi-python-client (pinned in .ci/run and regenerate.sh) for the vendored
# client in cfplan_client/generated. No post hooks: the output then depends on the generator's
# version alone (a formatter on PATH would change it), so CI can check it for staleness.
post_hooks: []
