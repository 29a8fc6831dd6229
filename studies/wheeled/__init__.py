"""The wheeled examples (Khepera, e-puck, marXbot): the figures farsa recorded for them."""
