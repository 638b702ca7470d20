name: ability
