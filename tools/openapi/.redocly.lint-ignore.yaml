# Problems the lint is told to ignore, each for a reason.
# StatusEvent and EndEvent are the data of the event stream's `status` and `end` events. OpenAPI
# 3.1 has no way to describe the events of a text/event-stream body, so they are referenced from
# the `x-sse-events` extension of that response, which the lint does not count as a use.
../../docs/openapi.yaml:
  no-unused-components:
    - '#/components/schemas/StatusEvent'
    - '#/components/schemas/EndEvent'
