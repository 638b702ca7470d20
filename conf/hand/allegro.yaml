name: allegro
