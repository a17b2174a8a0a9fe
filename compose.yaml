# Scale-out: two cfplan replicas on one PostgreSQL (README "Scale-out").
#
#   docker compose up --build        # replicas on http://127.0.0.1:8081 and :8082
#
# Either replica takes any request: a task posted to one may be planned by the other, its
# events and setpoints are served by both. When one is stopped (`docker compose stop
# replica-a`: SIGTERM) it hands its running tasks back and the other takes them over at once;
# when one dies, the other takes its tasks over once their lease (--lease, 10 s) expired.
# (No Docker engine runs on the development machines: this file passes `docker-compose config`
# (Debian's 1.29.2) but has not been brought up; tests/scale_out.rs runs the same set-up with
# real processes.)
services:
  db:
    image: postgres:15.18-bookworm
    environment:
      POSTGRES_USER: cfplan
      POSTGRES_PASSWORD: cfplan
      POSTGRES_DB: cfplan
    volumes:
      - cfplan-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "cfplan", "-d", "cfplan"]
      interval: 2s
      timeout: 3s
      retries: 30

  replica-a: &replica
    build: .
    depends_on:
      db:
        condition: service_healthy
    # The image's default command names a SQLite file; here the shared database instead
    # (the schema is migrated by whichever replica starts first, under a lock).
    command: ["serve", "--addr", "0.0.0.0:8080", "--workers", "2",
              "--db", "postgres://cfplan:cfplan@db/cfplan"]
    environment:
      RUST_LOG: info
    ports:
      - "127.0.0.1:8081:8080"

  replica-b:
    <<: *replica
    ports:
      - "127.0.0.1:8082:8080"

volumes:
  cfplan-pg:
