name: schunk
